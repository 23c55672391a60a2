precision mediump float;
void main() {
  vec4 v = vec4(1.0, 2.0, 3.0, 4.0) * (gl_FragCoord.x * 2.0);
  v.xz = v.zx;
  vec2 w = v.wy;
  v.yw += w;
  vec3 c = v.rgb;
  gl_FragColor = vec4(c.zyx, v.a).zyxw;
}
// v = (3, 6, 1, 6); c.zyx = (1, 6, 3); .zyxw = (3, 6, 1, 6)
// expect: gl_FragColor = (3.0, 6.0, 1.0, 6.0)
