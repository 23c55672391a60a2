precision mediump float;
void main() {
  float one = gl_FragCoord.x * 2.0;
  mat2 m = mat2(one, 2.0, 3.0, 4.0);
  vec2 v = vec2(1.0, one);
  vec2 mv = m * v;
  vec2 vm = v * m;
  mat2 mm = m * m;
  gl_FragColor = vec4(mv.x, vm.y, mm[0][1], mm[1][0]);
}
// m*v = (4, 6); v*m = (3, 7); m*m = [(7, 10), (15, 22)]
// expect: gl_FragColor = (4.0, 7.0, 10.0, 15.0)
