#extension GL_OES_standard_derivatives : enable
precision mediump float;
#define SCALE(v) ((v) * 2.0)
#if defined(GL_ES) && GL_FRAGMENT_PRECISION_HIGH == 1 && GL_OES_standard_derivatives == 1
const float precision_high = 1.0;
#else
const float precision_high = 0.0;
#endif
#ifdef UNDEFINED_NAME
#error this must not be reached
#endif
void main() {
  float line = float(__LINE__);
  float version = float(__VERSION__);
  float slope = dFdx(gl_FragCoord.x);
  gl_FragColor = vec4(precision_high, line, SCALE(version) / 100.0, slope);
}
// expect: gl_FragColor = (1.0, 13.0, 2.0, 1.0)
