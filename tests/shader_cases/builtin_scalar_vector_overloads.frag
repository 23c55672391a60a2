precision highp float;
void main() {
  float x = gl_FragCoord.x;  // 0.5
  vec3 v = vec3(x, 2.0 * x, 3.0 * x);  // (0.5, 1, 1.5)
  vec3 a = min(v, 0.75) + max(v, 1.25);            // (0.5+1.25, 0.75+1.25, 0.75+1.5)
  vec3 b = clamp(v, 0.6, 1.2);                     // (0.6, 1, 1.2)
  vec3 c = mix(v, vec3(2.0), 0.5);                 // (1.25, 1.5, 1.75)
  vec3 d = step(1.0, v);                           // (0, 1, 1)
  vec3 e = smoothstep(0.0, 2.0, v);                // t = (0.25, 0.5, 0.75): (0.15625, 0.5, 0.84375)
  vec2 f = mod(vec2(5.0, 7.0), 3.0);               // (2, 1)
  vec4 g = pow(vec4(x), vec4(2.0));                // 0.25
  gl_FragColor = vec4(a.x + a.y + a.z, b.x + b.y + b.z, c.x + c.y + c.z + d.x + d.y + d.z,
                      e.x + e.y + e.z + f.x + f.y + g.w);
}
// expect: gl_FragColor = (6.0, 2.8, 6.5, 4.75)
