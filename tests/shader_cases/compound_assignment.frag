precision mediump float;
void main() {
  vec3 v = vec3(1.0, 2.0, 3.0) * (gl_FragCoord.x * 2.0);
  v *= 2.0;
  v -= vec3(1.0);
  v /= vec3(1.0, 3.0, 5.0);
  mat2 m = mat2(2.0);
  vec2 w = vec2(1.0, 2.0);
  w *= m;
  m *= m;
  m *= 0.5;
  gl_FragColor = vec4(v.x + v.y + v.z, w.y, m[1][1], m[0][1]);
}
// expect: gl_FragColor = (3.0, 4.0, 2.0, 0.0)
