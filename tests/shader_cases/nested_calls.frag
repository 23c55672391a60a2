precision mediump float;
float square(float x) { return x * x; }
float sum_of_squares(float a, float b) { return square(a) + square(b); }
vec3 shade(vec3 c, float k) {
  vec3 r = c * k;
  return r;
}
void main() {
  gl_FragColor = vec4(shade(vec3(1.0, 0.5, 0.0), sum_of_squares(1.0, gl_FragCoord.x * 4.0)), 1.0);
}
// expect: gl_FragColor = (5.0, 2.5, 0.0, 1.0)
