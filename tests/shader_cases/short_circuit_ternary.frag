precision mediump float;
int calls = 0;
bool bump() {
  calls++;
  return true;
}
void main() {
  float x = gl_FragCoord.x;
  bool a = x > 1.0 && bump();
  bool b = x < 1.0 || bump();
  bool c = x < 1.0 && bump();
  float t = x > 0.0 ? 1.0 / x : 0.0;
  float u = c ? float(calls) : -1.0;
  gl_FragColor = vec4(float(a), float(b), t, u);
}
// Only the third bump() runs.
// expect: gl_FragColor = (0.0, 1.0, 2.0, 1.0)
