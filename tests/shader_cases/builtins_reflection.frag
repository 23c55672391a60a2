precision highp float;
void main() {
  vec3 I = normalize(vec3(1.0, -1.0, 0.0)) * (gl_FragCoord.x * 2.0);
  vec3 N = vec3(0.0, 1.0, 0.0);
  vec3 R = reflect(I, N);
  vec3 F = faceforward(N, I, N);
  vec3 T = refract(I, N, 1.0);
  gl_FragColor = vec4(R.x, R.y, F.y, T.y);
}
// expect: gl_FragColor = (0.70710678, 0.70710678, 1.0, -0.70710678)
