// BoxBufferGeometry and PlaneBufferGeometry (r92).
#include <cmath>

#include "runtime/threejs/geometry.h"

namespace glint {

namespace {

// One face of the box: a grid in the (u, v) axes at w = depth / 2, as r92's
// buildPlane lays it out. Axes are 0 = x, 1 = y, 2 = z.
void build_box_face(GeneratedBuffers& buffers, int u, int v, int w, double u_direction, double v_direction,
                    double width, double height, double depth, double grid_x, double grid_y, int material_index) {
  const double segment_width = width / grid_x;
  const double segment_height = height / grid_y;
  const double width_half = width / 2;
  const double height_half = height / 2;
  const double depth_half = depth / 2;
  const uint32_t first_vertex = buffers.vertex_count();
  const uint32_t group_start = static_cast<uint32_t>(buffers.index.size());

  for (double iy = 0; iy < grid_y + 1; ++iy) {
    const double y = iy * segment_height - height_half;
    for (double ix = 0; ix < grid_x + 1; ++ix) {
      const double x = ix * segment_width - width_half;
      double vector[3];
      vector[u] = x * u_direction;
      vector[v] = y * v_direction;
      vector[w] = depth_half;
      for (double component : vector) buffers.positions.push_back(static_cast<float>(component));
      vector[u] = 0;
      vector[v] = 0;
      vector[w] = depth > 0 ? 1 : -1;
      for (double component : vector) buffers.normals.push_back(static_cast<float>(component));
      buffers.uvs.push_back(static_cast<float>(ix / grid_x));
      buffers.uvs.push_back(static_cast<float>(1 - (iy / grid_y)));
    }
  }

  const uint32_t row = static_cast<uint32_t>(grid_x) + 1;
  for (uint32_t iy = 0; iy < grid_y; ++iy) {
    for (uint32_t ix = 0; ix < grid_x; ++ix) {
      const uint32_t a = first_vertex + ix + row * iy;
      const uint32_t b = first_vertex + ix + row * (iy + 1);
      const uint32_t c = first_vertex + (ix + 1) + row * (iy + 1);
      const uint32_t d = first_vertex + (ix + 1) + row * iy;
      buffers.index.insert(buffers.index.end(), {a, b, d, b, c, d});
    }
  }
  buffers.groups.push_back({group_start, static_cast<uint32_t>(buffers.index.size()) - group_start, material_index});
}

}  // namespace

GeneratedBuffers box_buffers(const BoxParameters& parameters, const std::string& what) {
  const double width = or_default(parameters.width, 1);
  const double height = or_default(parameters.height, 1);
  const double depth = or_default(parameters.depth, 1);
  const double width_segments = floor_or_default(parameters.width_segments, 1);
  const double height_segments = floor_or_default(parameters.height_segments, 1);
  const double depth_segments = floor_or_default(parameters.depth_segments, 1);
  GeneratedBuffers buffers;
  if (width_segments < 1 || height_segments < 1 || depth_segments < 1) return buffers;
  check_vertex_budget(2 * ((depth_segments + 1) * (height_segments + 1) + (width_segments + 1) * (depth_segments + 1) +
                           (width_segments + 1) * (height_segments + 1)),
                      what);

  constexpr int x = 0, y = 1, z = 2;
  build_box_face(buffers, z, y, x, -1, -1, depth, height, width, depth_segments, height_segments, 0);   // +x
  build_box_face(buffers, z, y, x, 1, -1, depth, height, -width, depth_segments, height_segments, 1);   // -x
  build_box_face(buffers, x, z, y, 1, 1, width, depth, height, width_segments, depth_segments, 2);      // +y
  build_box_face(buffers, x, z, y, 1, -1, width, depth, -height, width_segments, depth_segments, 3);    // -y
  build_box_face(buffers, x, y, z, 1, -1, width, height, depth, width_segments, height_segments, 4);    // +z
  build_box_face(buffers, x, y, z, -1, -1, width, height, -depth, width_segments, height_segments, 5);  // -z
  return buffers;
}

GeneratedBuffers plane_buffers(const PlaneParameters& parameters, const std::string& what) {
  const double width = or_default(parameters.width, 1);
  const double height = or_default(parameters.height, 1);
  const double width_half = width / 2;
  const double height_half = height / 2;
  const double grid_x = floor_or_default(parameters.width_segments, 1);
  const double grid_y = floor_or_default(parameters.height_segments, 1);
  GeneratedBuffers buffers;
  if (grid_x < 1 || grid_y < 1) return buffers;
  check_vertex_budget((grid_x + 1) * (grid_y + 1), what);
  const double segment_width = width / grid_x;
  const double segment_height = height / grid_y;

  for (double iy = 0; iy < grid_y + 1; ++iy) {
    const double y = iy * segment_height - height_half;
    for (double ix = 0; ix < grid_x + 1; ++ix) {
      const double x = ix * segment_width - width_half;
      buffers.positions.insert(buffers.positions.end(), {static_cast<float>(x), static_cast<float>(-y), 0.0f});
      buffers.normals.insert(buffers.normals.end(), {0.0f, 0.0f, 1.0f});
      buffers.uvs.push_back(static_cast<float>(ix / grid_x));
      buffers.uvs.push_back(static_cast<float>(1 - (iy / grid_y)));
    }
  }
  const uint32_t row = static_cast<uint32_t>(grid_x) + 1;
  for (uint32_t iy = 0; iy < grid_y; ++iy) {
    for (uint32_t ix = 0; ix < grid_x; ++ix) {
      const uint32_t a = ix + row * iy;
      const uint32_t b = ix + row * (iy + 1);
      const uint32_t c = (ix + 1) + row * (iy + 1);
      const uint32_t d = (ix + 1) + row * iy;
      buffers.index.insert(buffers.index.end(), {a, b, d, b, c, d});
    }
  }
  return buffers;
}

}  // namespace glint
