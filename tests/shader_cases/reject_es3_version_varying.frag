#version 300 es
precision mediump float;
varying vec3 v_normal;
out vec4 color;
void main() {
  color = vec4(v_normal, 1.0);
}
// expect error line 3: GLSL ES 3.00, which '#version 300 es' on line 1 selects, has no varying
