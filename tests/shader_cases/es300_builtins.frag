#version 300 es
precision highp float;
out vec4 color;
void main() {
  float x = gl_FragCoord.x;
  mat3 m = mat3(2.0, 0.0, 0.0, 0.0, 3.0, 0.0, 1.0, 0.0, 8.0 * x);
  float flags = float(isnan(x)) + float(isinf(x));
  color = vec4(trunc(-5.4 * x), tanh(x), sinh(x) + cosh(x), determinant(m) + flags);
}
// A GLSL ES 3.00 output plays gl_FragColor's part. sinh + cosh = e^x.
// expect: gl_FragColor = (-2.0, 0.462117157, 1.64872127, 24.0)
