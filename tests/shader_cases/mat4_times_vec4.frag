precision highp float;
void main() {
  mat4 m = mat4(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0) *
           (gl_FragCoord.x * 2.0);
  vec4 v = vec4(1.0, 0.0, 0.0, 1.0);
  gl_FragColor = m * v;
}
// Column-major: m * v = column 0 + column 3.
// expect: gl_FragColor = (14.0, 16.0, 18.0, 20.0)
