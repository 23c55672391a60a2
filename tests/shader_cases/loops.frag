precision mediump float;
void main() {
  float sum = 0.0;
  for (int i = 0; i < 10; i++) {
    if (i == 2) continue;
    if (i == 5) break;
    sum += float(i);
  }
  int n = 0;
  while (n < 3) n++;
  float d = 0.0;
  do {
    d += 0.5;
  } while (d < gl_FragCoord.x * 4.0);
  gl_FragColor = vec4(sum, float(n), d, 1.0);
}
// 0 + 1 + 3 + 4 = 8
// expect: gl_FragColor = (8.0, 3.0, 2.0, 1.0)
