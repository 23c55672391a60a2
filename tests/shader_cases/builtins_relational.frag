precision mediump float;
void main() {
  vec3 a = vec3(1.0, 2.0, 3.0) * (gl_FragCoord.x * 2.0);
  vec3 b = vec3(2.0);
  bvec3 lt = lessThan(a, b);
  bvec3 le = lessThanEqual(a, b);
  bvec3 eq = equal(a, b);
  bool more = any(greaterThan(a, b)) && !all(notEqual(a, b)) && all(greaterThanEqual(a + 2.0, b));
  gl_FragColor = vec4(float(any(lt)), float(all(le)), float(eq.y), float(not(eq).x && more));
}
// expect: gl_FragColor = (1.0, 0.0, 1.0, 1.0)
