precision mediump float;
void split(in vec2 v, out float x, inout float y) {
  x = v.x;
  y += v.y;
}
float twice(float a) { return a * 2.0; }
void main() {
  float x = 0.0, y = 1.0;
  split(vec2(3.0, 4.0), x, y);
  vec4 v = vec4(0.0);
  split(vec2(gl_FragCoord.x, 2.0), v.z, v.w);
  gl_FragColor = vec4(x, y, twice(v.z), v.w);
}
// expect: gl_FragColor = (3.0, 5.0, 1.0, 2.0)
