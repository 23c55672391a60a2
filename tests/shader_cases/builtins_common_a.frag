precision highp float;
void main() {
  float x = gl_FragCoord.x;
  gl_FragColor = vec4(clamp(x * 3.0, 0.0, 1.0), mix(2.0, 4.0, x), step(0.6, x), smoothstep(0.0, 1.0, x));
}
// expect: gl_FragColor = (1.0, 3.0, 0.0, 0.5)
