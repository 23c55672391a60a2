// Projection matrices as r92's PerspectiveCamera and OrthographicCamera
// compute them in updateProjectionMatrix (no view offset, filmOffset 0).
#include <cmath>

#include "runtime/threejs/geometry.h"

namespace glint {

glm::dmat4 three_projection(const CameraParameters& camera) {
  if (camera.perspective) {
    // _Math.DEG2RAD * 0.5 * fov, evaluated left to right as in the JavaScript.
    const double deg2rad = M_PI / 180.0;
    const double near = camera.near;
    const double top = near * std::tan(deg2rad * 0.5 * camera.fov) / camera.zoom;
    const double height = 2 * top;
    const double width = camera.aspect * height;
    const double left = -0.5 * width;
    return three_make_perspective(left, left + width, top, top - height, near, camera.far);
  }
  const double dx = (camera.right - camera.left) / (2 * camera.zoom);
  const double dy = (camera.top - camera.bottom) / (2 * camera.zoom);
  const double cx = (camera.right + camera.left) / 2;
  const double cy = (camera.top + camera.bottom) / 2;
  return three_make_orthographic(cx - dx, cx + dx, cy + dy, cy - dy, camera.near, camera.far);
}

void set_camera_projection(Camera& camera, const CameraParameters& parameters) {
  camera.perspective = parameters.perspective;
  camera.fov = static_cast<float>(parameters.fov);
  camera.aspect = static_cast<float>(parameters.aspect);
  camera.zoom = static_cast<float>(parameters.zoom);
  camera.near = static_cast<float>(parameters.near);
  camera.far = static_cast<float>(parameters.far);
  camera.left = static_cast<float>(parameters.left);
  camera.right = static_cast<float>(parameters.right);
  camera.top = static_cast<float>(parameters.top);
  camera.bottom = static_cast<float>(parameters.bottom);
  camera.projection_exact = three_projection(parameters);
  camera.projection = glm::mat4(camera.projection_exact);
}

CameraParameters camera_parameters(const Camera& camera) {
  CameraParameters parameters;
  parameters.perspective = camera.perspective;
  parameters.fov = camera.fov;
  parameters.aspect = camera.aspect;
  parameters.zoom = camera.zoom;
  parameters.near = camera.near;
  parameters.far = camera.far;
  parameters.left = camera.left;
  parameters.right = camera.right;
  parameters.top = camera.top;
  parameters.bottom = camera.bottom;
  return parameters;
}

}  // namespace glint
