#extension GL_OES_standard_derivatives : enable
precision mediump float;
void main() {
  float x = gl_FragCoord.x * 2.0;
  float y = gl_FragCoord.y * 3.0;
  gl_FragColor = vec4(dFdx(x), dFdy(y), fwidth(gl_FragCoord.x), dFdx(y) + 1.0);
}
// expect: gl_FragColor = (2.0, 3.0, 1.0, 1.0)
