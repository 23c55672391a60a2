precision mediump float;
void main() {
  float x = gl_FragCoord.x;
  vec3 a = x > 0.0 ? vec3(1.0, 2.0, 3.0) : vec3(0.0);
  vec3 b = x < 0.0 ? vec3(1.0) : vec3(4.0) / vec3(x);
  gl_FragColor = vec4(a.xy, b.x, a.z + b.z);
}
// expect: gl_FragColor = (1.0, 2.0, 8.0, 11.0)
