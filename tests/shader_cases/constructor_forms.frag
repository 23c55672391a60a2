precision highp float;
void main() {
  float x = gl_FragCoord.x * 2.0;  // 1
  mat4 big = mat4(x, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0);
  mat3 upper = mat3(big);          // columns (1,2,3) (5,6,7) (9,10,11)
  mat2 small = mat2(upper);        // (1,2) (5,6)
  mat4 grown = mat4(small);        // identity beyond the 2×2
  mat3 from_two = mat3(mat2(x));   // diagonal 1, 1, 1
  vec4 flattened = vec4(small);         // (1, 2, 5, 6)
  vec3 mixed = vec3(vec2(x, 2.0), 3);
  ivec2 truncated = ivec2(vec2(2.9, -2.9));
  bvec3 truth = bvec3(0.0, 2, x);
  vec3 from_bools = vec3(truth);
  gl_FragColor = vec4(upper[2][2] + small[1][1] + grown[3][3] + grown[2][3] + from_two[2][2],
                      flattened.z + mixed.z, float(truncated.x + truncated.y), from_bools.x + from_bools.y + from_bools.z);
}
// 11 + 6 + 1 + 0 + 1; 5 + 3; 2 - 2; 0 + 1 + 1
// expect: gl_FragColor = (19.0, 8.0, 0.0, 2.0)
