precision mediump float;
void main() {
  mat3 m = mat3(gl_FragCoord.x * 2.0);
  m[1] = vec3(2.0, 3.0, 4.0);
  m[2][0] = 5.0;
  mat4 big = mat4(m);
  mat2 small = mat2(m);
  mat3 sum = m + m * 0.5;
  gl_FragColor = vec4(big[1][2] + big[3][3], small[1][1], sum[2][0], matrixCompMult(m, m)[1][1]);
}
// big keeps m's 3x3 and the identity's last column; small is m's top-left 2x2.
// expect: gl_FragColor = (5.0, 3.0, 7.5, 9.0)
