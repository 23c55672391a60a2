precision mediump float;
void clip_below(float x, float limit) {
  if (x < limit) discard;
}
void main() {
  gl_FragColor = vec4(0.5);
  clip_below(gl_FragCoord.x, 0.75);
  gl_FragColor = vec4(1.0);
}
// expect discard
