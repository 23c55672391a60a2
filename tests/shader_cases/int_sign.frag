#version 300 es
precision mediump float;
out vec4 color;
void main() {
  int x = int(gl_FragCoord.x * 8.0);  // 4
  ivec3 v = sign(ivec3(-x, 0, x));
  color = vec4(float(v.x), float(v.y), float(v.z), float(sign(x - 9)));
}
// GLSL ES 3.00 §8.3: sign of an int (ES 1.00 has only the float forms).
// expect: gl_FragColor = (-1.0, 0.0, 1.0, -1.0)
