precision mediump float;
struct Material {
  vec3 color;
  float shininess;
};
uniform Material material;
uniform bool enabled;
void main() {
  float s = gl_FrontFacing ? material.shininess : -1.0;
  gl_FragColor = vec4(material.color * 2.0, s);
}
// uniform: material = (0.25, 0.125, 0.5, 20.0)
// expect: gl_FragColor = (0.5, 0.25, 1.0, 20.0)
