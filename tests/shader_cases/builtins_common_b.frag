precision highp float;
void main() {
  float x = gl_FragCoord.x;
  vec2 v = vec2(-x, x * 3.0);
  vec2 m = max(v, 0.25) + min(v, vec2(0.0, 1.0));
  gl_FragColor = vec4(fract(v.y) + mod(14.0 * x, 3.0), abs(v.x) + floor(v.x), ceil(x) + sign(v.x), m.x + m.y);
}
// fract(1.5) + mod(7, 3) = 1.5; 0.5 + -1; 1 + -1; (0.25 - 0.5) + (1.5 + 1)
// expect: gl_FragColor = (1.5, -0.5, 0.0, 2.25)
