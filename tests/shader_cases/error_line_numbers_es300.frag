#version 300 es
precision mediump float;
out vec4 color;
void main() {
  color = vec4(1.0);
  color.x = undefined_name;
}
// expect error line 6: undeclared identifier
