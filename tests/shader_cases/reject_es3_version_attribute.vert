#version 300 es
attribute vec4 corner;
void main() {
  gl_Position = corner;
}
// expect error line 2: GLSL ES 3.00, which '#version 300 es' on line 1 selects, has no attribute
