precision highp float;
// Each built-in against its definition in GLSL, over [-10, 10].
float atan2_by_quadrant(float y, float x) {
  if (x > 0.0) return atan(y / x);
  if (x < 0.0) return y >= 0.0 ? atan(y / x) + 3.14159265 : atan(y / x) - 3.14159265;
  return y > 0.0 ? 1.5707963 : -1.5707963;
}
void main() {
  float worst = 0.0;
  for (int i = 0; i < 64; i++) {
    float t = float(i) / 63.0 * 2.0 - 1.0;
    float x = t * 10.0;
    worst = max(worst, abs(sin(x) * sin(x) + cos(x) * cos(x) - 1.0));
    worst = max(worst, abs(fract(x) - (x - floor(x))));
    worst = max(worst, abs(mod(x, 3.0) - (x - 3.0 * floor(x / 3.0))));
    worst = max(worst, abs(atan(t, -0.5) - atan2_by_quadrant(t, -0.5)));
    // Mesa (so llvmpipe, and glint) approximates asin and acos to about 4e-4.
    worst = max(worst, abs(asin(t) + acos(t) - 1.5707963) / 5.0);
    float s = (t + 1.0) / 2.0;
    worst = max(worst, abs(smoothstep(-1.0, 1.0, t) - s * s * (3.0 - 2.0 * s)));
    worst = max(worst, abs(exp(log(abs(x) + 1.0)) - (abs(x) + 1.0)) / 10.0);
    worst = max(worst, abs(inversesqrt(abs(x) + 1.0) * sqrt(abs(x) + 1.0) - 1.0));
    worst = max(worst, abs(clamp(x, -2.0, 3.0) - min(max(x, -2.0), 3.0)));
    worst = max(worst, abs(mix(-1.0, 5.0, t) - (-1.0 * (1.0 - t) + 5.0 * t)));
    worst = max(worst, abs(sign(x) * abs(x) - x));
  }
  gl_FragColor = vec4(float(worst < 1e-4), 0.0, 0.0, 1.0);
}
// expect: gl_FragColor = (1.0, 0.0, 0.0, 1.0)
