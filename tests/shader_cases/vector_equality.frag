precision mediump float;
void main() {
  vec3 a = vec3(1.0, 2.0, 3.0) * (gl_FragCoord.x * 2.0);
  vec3 b = a;
  b.z = 4.0;
  bool same = a == b;
  bool different = a != b;
  ivec2 i = ivec2(int(gl_FragCoord.x * 2.0), 2);
  bool integers_same = i == ivec2(1, 2);
  gl_FragColor = vec4(float(same), float(different), float(integers_same), float(a.xy == b.xy));
}
// expect: gl_FragColor = (0.0, 1.0, 1.0, 1.0)
