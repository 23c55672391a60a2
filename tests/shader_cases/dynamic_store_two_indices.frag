precision mediump float;
struct Grid { float pad; mat3 cells[2]; };
void main() {
  int n = int(gl_FragCoord.x * 2.0);  // 1, known only at run time
  mat3 m = mat3(0.0);
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      m[i][j] = float(i * 3 + j);
    }
  }
  Grid g;
  g.pad = 7.0;
  g.cells[0] = mat3(0.0);
  g.cells[1] = mat3(0.0);
  g.cells[n][n + 1][n] = 5.0;  // cells[1][2][1]
  gl_FragColor = vec4(m[2][1], m[n][n + 1], g.cells[1][2][1], g.pad + g.cells[0][2][1]);
}
// m[2][1] = 7, m[1][2] = 5
// expect: gl_FragColor = (7.0, 5.0, 5.0, 7.0)
