precision mediump float;
struct Light { vec3 color; float intensity; };
struct Scene { Light lights[2]; float ambient; };
void main() {
  Scene s;
  s.lights[0] = Light(vec3(1.0, 0.5, 0.25), 2.0);
  s.lights[1].color = vec3(0.0, 1.0, 0.0);
  s.lights[1].intensity = gl_FragCoord.x;
  s.ambient = 0.1;
  vec3 c = s.lights[0].color * s.lights[0].intensity + s.lights[1].color * s.lights[1].intensity;
  Light copy = s.lights[0];
  bool same = copy == s.lights[0];
  gl_FragColor = vec4(c, s.ambient + (same ? 0.0 : 100.0));
}
// expect: gl_FragColor = (2.0, 1.5, 0.5, 0.1)
