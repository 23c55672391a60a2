precision mediump float;
const float kScale = 2.0;
const vec3 kColor = vec3(0.25, 0.5, 1.0);
float counter = 1.5;
float zeroed;
void bump() { counter += kScale; }
void main() {
  bump();
  bump();
  gl_FragColor = vec4(kColor.xy * kScale, counter, zeroed);
}
// expect: gl_FragColor = (0.5, 1.0, 5.5, 0.0)
