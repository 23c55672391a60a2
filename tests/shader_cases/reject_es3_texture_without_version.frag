precision mediump float;
uniform samplerCube environment;
void main() {
  gl_FragColor = texture(environment, vec3(1.0));
}
// expect error line 4: texture() is GLSL ES 3.00, and without '#version 300 es' this shader is GLSL ES 1.00
