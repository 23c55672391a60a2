precision mediump float;

varying vec3 normal_vector;

void main() {
  float highlight = pow(max(normal_vector.z, 0.0), shininess);
  gl_FragColor = vec4(vec3(highlight), 1.0);
}
