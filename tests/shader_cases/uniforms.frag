precision mediump float;
uniform vec3 tint;
uniform float unused_scale;
uniform mat2 rotation;
void main() {
  vec2 r = rotation * vec2(1.0, 0.0);
  gl_FragColor = vec4(tint.xy, r.y, tint.z);
}
// uniform: tint = (0.5, 0.25, 1.0)
// uniform: unused_scale = (7.0)
// uniform: rotation = (0.0, 1.0, -1.0, 0.0)
// expect: gl_FragColor = (0.5, 0.25, 1.0, 1.0)
