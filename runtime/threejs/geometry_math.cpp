// three.js r92's Vector3 / Matrix3 / Matrix4 / Quaternion arithmetic on
// float64, written out in the same operation order as the JavaScript so the
// rounding is the same.
#include <cmath>
#include <cstdio>
#include <limits>

#include "runtime/threejs/geometry.h"

namespace glint {

namespace {

double element(const glm::dmat4& matrix, int i) { return matrix[i / 4][i % 4]; }
void set_element(glm::dmat4& matrix, int i, double value) { matrix[i / 4][i % 4] = value; }

}  // namespace

double absent() { return std::numeric_limits<double>::quiet_NaN(); }
bool is_absent(double value) { return std::isnan(value); }

double or_default(double value, double fallback) {
  return (std::isnan(value) || value == 0.0) ? fallback : value;
}

double floor_or_default(double value, double fallback) { return or_default(std::floor(value), fallback); }

double defined_or(double value, double fallback) { return std::isnan(value) ? fallback : value; }

void check_vertex_budget(double count, const std::string& what) {
  if (!(count <= kMaxGeneratedVertices)) {
    char text[64];
    std::snprintf(text, sizeof text, "%.0f", count);
    throw SceneError(what + ": the segment counts ask for " + text + " vertices; glint refuses more than " +
                     std::to_string(static_cast<long long>(kMaxGeneratedVertices)));
  }
}

glm::dvec3 three_normalize(const glm::dvec3& vector) {
  double length = std::sqrt(vector.x * vector.x + vector.y * vector.y + vector.z * vector.z);
  // Vector3.divideScalar multiplies by the reciprocal rather than dividing.
  double scale = 1.0 / (length != 0.0 ? length : 1.0);
  return glm::dvec3(vector.x * scale, vector.y * scale, vector.z * scale);
}

glm::dvec3 three_cross(const glm::dvec3& a, const glm::dvec3& b) {
  return glm::dvec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

glm::dmat4 three_matrix_from_elements(const double* elements16) {
  glm::dmat4 matrix(1.0);
  for (int i = 0; i < 16; ++i) set_element(matrix, i, elements16[i]);
  return matrix;
}

glm::dmat4 three_exact_or(const glm::dmat4& exact, const glm::mat4& rounded) {
  return glm::mat4(exact) == rounded ? exact : glm::dmat4(rounded);
}

glm::dmat4 three_multiply(const glm::dmat4& a, const glm::dmat4& b) {
  // Row r of a times column c of b, summed left to right as Matrix4.multiplyMatrices does.
  glm::dmat4 result(0.0);
  for (int row = 0; row < 4; ++row) {
    for (int column = 0; column < 4; ++column) {
      double sum = a[0][row] * b[column][0] + a[1][row] * b[column][1];
      sum = sum + a[2][row] * b[column][2];
      sum = sum + a[3][row] * b[column][3];
      result[column][row] = sum;
    }
  }
  return result;
}

glm::dmat4 three_inverse(const glm::dmat4& m) {
  const double n11 = element(m, 0), n21 = element(m, 1), n31 = element(m, 2), n41 = element(m, 3);
  const double n12 = element(m, 4), n22 = element(m, 5), n32 = element(m, 6), n42 = element(m, 7);
  const double n13 = element(m, 8), n23 = element(m, 9), n33 = element(m, 10), n43 = element(m, 11);
  const double n14 = element(m, 12), n24 = element(m, 13), n34 = element(m, 14), n44 = element(m, 15);

  const double t11 = n23 * n34 * n42 - n24 * n33 * n42 + n24 * n32 * n43 - n22 * n34 * n43 - n23 * n32 * n44 +
                     n22 * n33 * n44;
  const double t12 = n14 * n33 * n42 - n13 * n34 * n42 - n14 * n32 * n43 + n12 * n34 * n43 + n13 * n32 * n44 -
                     n12 * n33 * n44;
  const double t13 = n13 * n24 * n42 - n14 * n23 * n42 + n14 * n22 * n43 - n12 * n24 * n43 - n13 * n22 * n44 +
                     n12 * n23 * n44;
  const double t14 = n14 * n23 * n32 - n13 * n24 * n32 - n14 * n22 * n33 + n12 * n24 * n33 + n13 * n22 * n34 -
                     n12 * n23 * n34;
  const double det = n11 * t11 + n21 * t12 + n31 * t13 + n41 * t14;
  // r92 warns and returns the identity for a singular matrix.
  if (det == 0.0) return glm::dmat4(1.0);
  const double inv = 1.0 / det;

  glm::dmat4 r(0.0);
  set_element(r, 0, t11 * inv);
  set_element(r, 1, (n24 * n33 * n41 - n23 * n34 * n41 - n24 * n31 * n43 + n21 * n34 * n43 + n23 * n31 * n44 -
                     n21 * n33 * n44) * inv);
  set_element(r, 2, (n22 * n34 * n41 - n24 * n32 * n41 + n24 * n31 * n42 - n21 * n34 * n42 - n22 * n31 * n44 +
                     n21 * n32 * n44) * inv);
  set_element(r, 3, (n23 * n32 * n41 - n22 * n33 * n41 - n23 * n31 * n42 + n21 * n33 * n42 + n22 * n31 * n43 -
                     n21 * n32 * n43) * inv);
  set_element(r, 4, t12 * inv);
  set_element(r, 5, (n13 * n34 * n41 - n14 * n33 * n41 + n14 * n31 * n43 - n11 * n34 * n43 - n13 * n31 * n44 +
                     n11 * n33 * n44) * inv);
  set_element(r, 6, (n14 * n32 * n41 - n12 * n34 * n41 - n14 * n31 * n42 + n11 * n34 * n42 + n12 * n31 * n44 -
                     n11 * n32 * n44) * inv);
  set_element(r, 7, (n12 * n33 * n41 - n13 * n32 * n41 + n13 * n31 * n42 - n11 * n33 * n42 - n12 * n31 * n43 +
                     n11 * n32 * n43) * inv);
  set_element(r, 8, t13 * inv);
  set_element(r, 9, (n14 * n23 * n41 - n13 * n24 * n41 - n14 * n21 * n43 + n11 * n24 * n43 + n13 * n21 * n44 -
                     n11 * n23 * n44) * inv);
  set_element(r, 10, (n12 * n24 * n41 - n14 * n22 * n41 + n14 * n21 * n42 - n11 * n24 * n42 - n12 * n21 * n44 +
                      n11 * n22 * n44) * inv);
  set_element(r, 11, (n13 * n22 * n41 - n12 * n23 * n41 - n13 * n21 * n42 + n11 * n23 * n42 + n12 * n21 * n43 -
                      n11 * n22 * n43) * inv);
  set_element(r, 12, t14 * inv);
  set_element(r, 13, (n13 * n24 * n31 - n14 * n23 * n31 + n14 * n21 * n33 - n11 * n24 * n33 - n13 * n21 * n34 +
                      n11 * n23 * n34) * inv);
  set_element(r, 14, (n14 * n22 * n31 - n12 * n24 * n31 - n14 * n21 * n32 + n11 * n24 * n32 + n12 * n21 * n34 -
                      n11 * n22 * n34) * inv);
  set_element(r, 15, (n12 * n23 * n31 - n13 * n22 * n31 + n13 * n21 * n32 - n11 * n23 * n32 - n12 * n21 * n33 +
                      n11 * n22 * n33) * inv);
  return r;
}

glm::dmat3 three_normal_matrix(const glm::dmat4& m) {
  // Matrix3.setFromMatrix4, getInverse, transpose.
  const double n11 = m[0][0], n21 = m[0][1], n31 = m[0][2];
  const double n12 = m[1][0], n22 = m[1][1], n32 = m[1][2];
  const double n13 = m[2][0], n23 = m[2][1], n33 = m[2][2];
  const double t11 = n33 * n22 - n32 * n23;
  const double t12 = n32 * n13 - n33 * n12;
  const double t13 = n23 * n12 - n22 * n13;
  const double det = n11 * t11 + n21 * t12 + n31 * t13;
  if (det == 0.0) return glm::dmat3(1.0);
  const double inv = 1.0 / det;
  // The inverse in three.js element order (column-major)...
  double e[9];
  e[0] = t11 * inv;
  e[1] = (n31 * n23 - n33 * n21) * inv;
  e[2] = (n32 * n21 - n31 * n22) * inv;
  e[3] = t12 * inv;
  e[4] = (n33 * n11 - n31 * n13) * inv;
  e[5] = (n31 * n12 - n32 * n11) * inv;
  e[6] = t13 * inv;
  e[7] = (n21 * n13 - n23 * n11) * inv;
  e[8] = (n22 * n11 - n21 * n12) * inv;
  // ...then transposed: column c of the result is row c of the inverse.
  glm::dmat3 result(0.0);
  for (int column = 0; column < 3; ++column) {
    for (int row = 0; row < 3; ++row) result[column][row] = e[row * 3 + column];
  }
  return result;
}

glm::dvec4 three_quaternion_from_euler(const glm::dvec3& angles, const std::string& order) {
  const double c1 = std::cos(angles.x / 2), c2 = std::cos(angles.y / 2), c3 = std::cos(angles.z / 2);
  const double s1 = std::sin(angles.x / 2), s2 = std::sin(angles.y / 2), s3 = std::sin(angles.z / 2);
  if (order == "YXZ") {
    return {s1 * c2 * c3 + c1 * s2 * s3, c1 * s2 * c3 - s1 * c2 * s3, c1 * c2 * s3 - s1 * s2 * c3,
            c1 * c2 * c3 + s1 * s2 * s3};
  }
  if (order == "ZXY") {
    return {s1 * c2 * c3 - c1 * s2 * s3, c1 * s2 * c3 + s1 * c2 * s3, c1 * c2 * s3 + s1 * s2 * c3,
            c1 * c2 * c3 - s1 * s2 * s3};
  }
  if (order == "ZYX") {
    return {s1 * c2 * c3 - c1 * s2 * s3, c1 * s2 * c3 + s1 * c2 * s3, c1 * c2 * s3 - s1 * s2 * c3,
            c1 * c2 * c3 + s1 * s2 * s3};
  }
  if (order == "YZX") {
    return {s1 * c2 * c3 + c1 * s2 * s3, c1 * s2 * c3 + s1 * c2 * s3, c1 * c2 * s3 - s1 * s2 * c3,
            c1 * c2 * c3 - s1 * s2 * s3};
  }
  if (order == "XZY") {
    return {s1 * c2 * c3 - c1 * s2 * s3, c1 * s2 * c3 - s1 * c2 * s3, c1 * c2 * s3 + s1 * s2 * c3,
            c1 * c2 * c3 + s1 * s2 * s3};
  }
  // "XYZ", three.js's default order.
  return {s1 * c2 * c3 + c1 * s2 * s3, c1 * s2 * c3 - s1 * c2 * s3, c1 * c2 * s3 + s1 * s2 * c3,
          c1 * c2 * c3 - s1 * s2 * s3};
}

glm::dmat4 three_compose(const glm::dvec3& position, const glm::dvec4& quaternion, const glm::dvec3& scale) {
  const double x = quaternion.x, y = quaternion.y, z = quaternion.z, w = quaternion.w;
  const double x2 = x + x, y2 = y + y, z2 = z + z;
  const double xx = x * x2, xy = x * y2, xz = x * z2;
  const double yy = y * y2, yz = y * z2, zz = z * z2;
  const double wx = w * x2, wy = w * y2, wz = w * z2;
  glm::dmat4 m(0.0);
  set_element(m, 0, (1 - (yy + zz)) * scale.x);
  set_element(m, 4, (xy - wz) * scale.y);
  set_element(m, 8, (xz + wy) * scale.z);
  set_element(m, 1, (xy + wz) * scale.x);
  set_element(m, 5, (1 - (xx + zz)) * scale.y);
  set_element(m, 9, (yz - wx) * scale.z);
  set_element(m, 2, (xz - wy) * scale.x);
  set_element(m, 6, (yz + wx) * scale.y);
  set_element(m, 10, (1 - (xx + yy)) * scale.z);
  set_element(m, 12, position.x);
  set_element(m, 13, position.y);
  set_element(m, 14, position.z);
  set_element(m, 15, 1.0);
  return m;
}

glm::dmat4 three_make_perspective(double left, double right, double top, double bottom, double near, double far) {
  const double x = 2 * near / (right - left);
  const double y = 2 * near / (top - bottom);
  const double a = (right + left) / (right - left);
  const double b = (top + bottom) / (top - bottom);
  const double c = -(far + near) / (far - near);
  const double d = -2 * far * near / (far - near);
  glm::dmat4 m(0.0);
  set_element(m, 0, x);
  set_element(m, 5, y);
  set_element(m, 8, a);
  set_element(m, 9, b);
  set_element(m, 10, c);
  set_element(m, 11, -1.0);
  set_element(m, 14, d);
  return m;
}

glm::dmat4 three_make_orthographic(double left, double right, double top, double bottom, double near,
                                   double far) {
  const double w = 1.0 / (right - left);
  const double h = 1.0 / (top - bottom);
  const double p = 1.0 / (far - near);
  const double x = (right + left) * w;
  const double y = (top + bottom) * h;
  const double z = (far + near) * p;
  glm::dmat4 m(0.0);
  set_element(m, 0, 2 * w);
  set_element(m, 5, 2 * h);
  set_element(m, 10, -2 * p);
  set_element(m, 12, -x);
  set_element(m, 13, -y);
  set_element(m, 14, -z);
  set_element(m, 15, 1.0);
  return m;
}

}  // namespace glint
