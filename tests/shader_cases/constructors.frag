precision mediump float;
void main() {
  float one = gl_FragCoord.x * 2.0;
  vec3 a = vec3(one);
  vec4 b = vec4(a.xy, 2.0, 3.0 * one);
  vec2 c = vec2(b);
  mat2 m = mat2(one, 2.0, 3.0, 4.0);
  vec4 d = vec4(m);
  ivec2 iv = ivec2(3.7 * one, -2.5 * one);
  bool t = bool(iv.x);
  gl_FragColor = vec4(c.x + b.w, d.z, float(iv.y), t ? 1.0 : 0.0);
}
// expect: gl_FragColor = (4.0, 3.0, -2.0, 1.0)
