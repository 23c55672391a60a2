precision mediump float;
in vec3 v_normal;
void main() {
  gl_FragColor = vec4(v_normal, 1.0);
}
// expect error line 2: 'in' and 'out' declarations are GLSL ES 3.00, and without '#version 300 es' this shader is GLSL ES 1.00
