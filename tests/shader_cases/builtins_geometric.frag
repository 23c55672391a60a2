precision highp float;
void main() {
  float one = gl_FragCoord.x * 2.0;
  vec3 n = normalize(vec3(0.0, 3.0 * one, 4.0));
  float l = length(vec3(3.0, 4.0, 0.0) * one);
  float d = dot(vec3(1.0, 2.0, 3.0), vec3(one, 1.0, 1.0)) + distance(vec2(one, 0.0), vec2(one, 2.0));
  vec3 c = cross(vec3(one, 0.0, 0.0), vec3(0.0, 1.0, 0.0));
  gl_FragColor = vec4(n.y, l, d, c.z);
}
// expect: gl_FragColor = (0.6, 5.0, 8.0, 1.0)
