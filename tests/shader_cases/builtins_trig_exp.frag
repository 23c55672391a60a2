precision highp float;
void main() {
  float x = gl_FragCoord.x;
  gl_FragColor = vec4(sin(x), cos(x), pow(x, 2.0), sqrt(x * 8.0));
}
// expect: gl_FragColor = (0.479425539, 0.877582562, 0.25, 2.0)
