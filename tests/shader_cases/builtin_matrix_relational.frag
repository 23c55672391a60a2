precision highp float;
void main() {
  float x = gl_FragCoord.x * 2.0;  // 1
  mat2 m = matrixCompMult(mat2(x, 2.0, 3.0, 4.0), mat2(2.0, 3.0, 4.0, 5.0));  // (2, 6, 12, 20)
  bvec3 lt = lessThan(vec3(x, 2.0, 3.0), vec3(2.0));
  bvec3 ge = greaterThanEqual(ivec3(1, 2, 3), ivec3(int(x) + 1));
  bvec2 eq = equal(bvec2(true, false), bvec2(x > 0.0));
  bvec2 ne = notEqual(vec2(x), vec2(1.0, 2.0));
  float count = float(any(lt)) + float(all(ge)) + float(all(not(lt))) + float(eq.x) + float(ne.y);
  vec3 n = faceforward(vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, x));
  vec3 r = refract(vec3(0.0, -1.0, 0.0), vec3(0.0, 1.0, 0.0), 0.5);
  gl_FragColor = vec4(m[0][1] + m[1][1], count, n.z, r.y);
}
// any(lt) = 1, all(ge) = 0 (1 >= 2 fails), all(not(lt)) = 0, eq.x = 1, ne.y = 1
// expect: gl_FragColor = (26.0, 3.0, -1.0, -1.0)
