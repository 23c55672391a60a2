#version 300 es
precision mediump float;
void main() {
  gl_FragColor = vec4(1.0);
}
// expect error line 4: GLSL ES 3.00, which '#version 300 es' on line 1 selects, has no gl_FragColor
