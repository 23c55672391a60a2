precision mediump float;
struct Material { vec3 color; float shine; };
struct Light { vec3 color; float weights[2]; };
struct Scene { Light lights[2]; Material materials[2]; int count; };
void main() {
  float x = gl_FragCoord.x * 2.0;  // 1
  int one = int(x);
  // GLSL ES 1.00 §5.8: structs holding arrays cannot be assigned whole, so
  // their members are set one by one; array-free structs are copied.
  Scene s;
  s.lights[0].color = vec3(x, 0.5, 0.25);
  s.lights[one].color = s.lights[0].color * 2.0;
  s.lights[one].weights[one] = 3.0;
  s.lights[0].weights[0] = 1.0;
  s.materials[0] = Material(vec3(x), 4.0);
  s.materials[1] = s.materials[0];
  s.materials[one].shine = 8.0;
  s.count = 2;
  Material copy;
  copy = s.materials[0];
  // §5.7: == compares array-free structs field by field.
  bool same = copy == Material(vec3(1.0), 4.0);
  bool differ = s.materials[0] != s.materials[1];
  gl_FragColor = vec4(float(same) + float(differ), s.lights[1].color.y,
                      s.lights[1].weights[1] + s.lights[0].weights[0], float(s.count) + s.materials[1].shine);
}
// expect: gl_FragColor = (2.0, 1.0, 4.0, 10.0)
