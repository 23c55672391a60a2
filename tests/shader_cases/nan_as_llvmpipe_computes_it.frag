precision highp float;
// 0/0 from a uniform (so no compiler folds it), then what llvmpipe makes of
// it: min and max give the other operand, so a Cook-Torrance term whose
// N.L is 0 ends up 0 after max(..., 0.0) instead of turning the pixel black.
uniform float zero;
void main() {
  float nan = zero / zero;
  float clamped = max(nan, 0.0) + max(0.0, nan) + clamp(nan, 0.0, 1.0) + min(nan, 1.0) - 1.0;
  float stepped = step(0.5, nan) + step(nan, 0.5) + sign(nan) + smoothstep(0.0, 1.0, nan);
  float normalized = normalize(nan) + atan(nan) + pow(nan, 2.0) + float(int(nan) < 0);
  gl_FragColor = vec4(clamped, stepped, normalized, float(nan != nan));
}
// uniform: zero = (0.0)
// expect: gl_FragColor = (0.0, 0.0, 1.0, 1.0)
