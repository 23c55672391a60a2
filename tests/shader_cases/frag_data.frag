precision mediump float;
void main() {
  gl_FragData[0] = vec4(0.25, 0.5, 0.75, 1.0) * (gl_FragCoord.x * 2.0);
}
// gl_FragData[0] is the one colour output of WebGL 1, in the runner's gl_FragColor slot.
// expect: gl_FragColor = (0.25, 0.5, 0.75, 1.0)
