precision mediump float;
void main() {
  float total = 0.0;
  for (int i = 0; i < 4; i++) {
    if (i == 1) continue;
    for (int j = 0; j < 4; j++) {
      if (j > i) break;
      total += 1.0;
    }
  }
  int k = 0;
  float odd = 0.0;
  while (k < 6) {
    k++;
    if (k - (k / 2) * 2 == 0) continue;
    odd += float(k);
  }
  gl_FragColor = vec4(total, odd, 0.0, 1.0);
}
// total: 1 (i = 0) + 3 (i = 2) + 4 (i = 3); odd: 1 + 3 + 5
// expect: gl_FragColor = (8.0, 9.0, 0.0, 1.0)
