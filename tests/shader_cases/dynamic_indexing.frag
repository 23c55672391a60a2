precision mediump float;
void main() {
  float values[4];
  for (int i = 0; i < 4; i++) values[i] = float(i) * 2.0;
  int k = int(gl_FragCoord.x * 4.0);
  vec4 v = vec4(1.0, 2.0, 3.0, 4.0);
  v[k] = 10.0;
  mat2 m = mat2(1.0, 2.0, 3.0, 4.0);
  vec2 column = m[k - 1];
  gl_FragColor = vec4(values[k], values[k + 1], v.z, column.y);
}
// expect: gl_FragColor = (4.0, 6.0, 10.0, 4.0)
