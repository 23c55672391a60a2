precision mediump float;
void main() {
  int i = int(gl_FragCoord.x * 10.0);
  int a = i++;
  int b = ++i;
  float f = 1.5;
  float g = f--;
  vec2 v = vec2(1.0, 2.0);
  v++;
  gl_FragColor = vec4(float(a), float(b + i), g + f, v.y);
}
// expect: gl_FragColor = (5.0, 14.0, 2.0, 3.0)
