precision mediump float;
void main() {
  int seven = int(gl_FragCoord.x * 14.0);
  ivec2 v = ivec2(seven, -seven) / 2;
  ivec3 w = ivec3(1, 2, 3) * 2 + ivec3(seven);
  bvec2 b = bvec2(v.x > 0, w.z < 0);
  gl_FragColor = vec4(float(v.x), float(v.y), float(w.z), b.x && !b.y ? 1.0 : 0.0);
}
// Integer division truncates toward zero (GLSL ES 1.00 §5.9).
// expect: gl_FragColor = (3.0, -3.0, 13.0, 1.0)
