#version 300 es
precision mediump float;
uniform sampler2D map;
out vec4 color;
void main() {
  color = texture2D(map, vec2(0.5));
}
// expect error line 6: GLSL ES 3.00, which '#version 300 es' on line 1 selects, has no texture2D()
