precision highp float;
void main() {
  float x = gl_FragCoord.x;
  gl_FragColor = vec4(atan(x, x), atan(x * 2.0), radians(360.0 * x), log2(16.0 * x) + exp2(x * 2.0) + degrees(0.0));
}
// log2(8) + exp2(1) = 3 + 2
// expect: gl_FragColor = (0.785398163, 0.785398163, 3.14159265, 5.0)
