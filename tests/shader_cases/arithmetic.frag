precision mediump float;
void main() {
  float a = gl_FragCoord.x * 6.0;
  float b = a * 2.0 - 1.0;
  float c = b / 4.0;
  int i = int(a) * 3 / 2 - 1;
  gl_FragColor = vec4(a, b, c, float(i));
}
// expect: gl_FragColor = (3.0, 5.0, 1.25, 3.0)
