precision mediump float;
void main() {
  if (gl_FragCoord.x < 1.0) discard;
  gl_FragColor = vec4(1.0);
}
// expect discard
