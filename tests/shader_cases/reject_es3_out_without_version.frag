precision mediump float;
out vec4 fragColor;
void main() {
  fragColor = vec4(1.0);
}
// expect error line 2: 'in' and 'out' declarations are GLSL ES 3.00, and without '#version 300 es' this shader is GLSL ES 1.00
