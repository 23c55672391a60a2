precision mediump float;
uniform sampler2D map;
void main() {
  gl_FragColor = texture2D(map, vec2(0.5));
}
// expect error line 4: not supported yet
