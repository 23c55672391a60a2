precision mediump float;
float classify(float x) {
  if (x < 0.0) return -1.0;
  if (x < 1.0) return 0.5;
  return 2.0;
}
float first_above(float limit) {
  for (int i = 0; i < 10; i++) {
    if (float(i) > limit) return float(i);
  }
  return -1.0;
}
void main() {
  float a = classify(gl_FragCoord.x - 1.0);
  float b = classify(gl_FragCoord.x);
  float c = classify(gl_FragCoord.x + 5.0);
  gl_FragColor = vec4(a, b, c, first_above(gl_FragCoord.x * 6.0));
  if (c > 1.0) return;
  gl_FragColor = vec4(0.0);
}
// expect: gl_FragColor = (-1.0, 0.5, 2.0, 4.0)
