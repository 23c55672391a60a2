precision mediump float;
void main() {
  vec3 R = vec3(1.0);
  float s = dot(R, V);
  gl_FragColor = vec4(s);
}
// expect error line 4: undeclared identifier
