precision mediump float;
const float base = 2.0;
const vec2 pair = vec2(base, base * 3.0);
const int size = int(pair.y) - 2;     // 4, a constant expression
float global_scale = base * 0.5;      // run at the start of main
float values[size];
invariant varying vec2 unused_uv;
float shadow(float base) { return base + 1.0; }
void main() {
  float total = 0.0;
  for (int i = 0; i < size; i++) values[i] = float(i);
  float x = gl_FragCoord.x;
  {
    float x = 10.0;  // shadows the outer x
    total += x;
  }
  total += x + shadow(base) + global_scale + values[size - 1];
  gl_FragColor = vec4(total, pair.y, float(size), 0.0);
}
// 10 + 0.5 + 3 + 1 + 3
// expect: gl_FragColor = (17.5, 6.0, 4.0, 0.0)
