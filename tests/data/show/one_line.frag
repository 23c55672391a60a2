// A shader written on one line, as students paste it from a page.
varying vec3 normal_vector; void main() { vec3 N = normalize(normal_vector); float s = 0.0; for (int i = 0; i < 100000; i++) { s += N.x; } gl_FragColor = vec4(N * s, 1.0); }
