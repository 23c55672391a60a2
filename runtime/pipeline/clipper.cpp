// Sutherland–Hodgman clipping in homogeneous coordinates.
#include "runtime/pipeline/clipper.h"

#include <algorithm>
#include <cmath>

namespace glint {

namespace {

// Signed distance to each plane; >= 0 is inside. Mesa's draw module clips
// x and y at the view volume too (llvmpipe enables no guard band), so the
// rasterizer never sees coordinates far outside the framebuffer.
float plane_distance(int plane, const glm::vec4& p) {
  switch (plane) {
    case 0: return p.w - p.x;
    case 1: return p.w + p.x;
    case 2: return p.w - p.y;
    case 3: return p.w + p.y;
    case 4: return p.w + p.z;
    case 5: return p.w - p.z;
    default: return p.w - kMinimumClipW;
  }
}

// Mesa's draw clipper generates at most two vertices per plane.
constexpr int kMaxGeneratedVertices = 2 * kClipPlaneCount;

}  // namespace

uint32_t clip_outcode(const glm::vec4& position) {
  uint32_t code = 0;
  for (int plane = 0; plane < kClipPlaneCount; ++plane) {
    // `!(d >= 0)` also puts NaN positions outside, so they are dropped.
    if (!(plane_distance(plane, position) >= 0.0f)) code |= 1u << plane;
  }
  return code;
}

Clipper::Clipper(uint32_t varying_components)
    : components_(varying_components), storage_(static_cast<size_t>(kMaxGeneratedVertices) * varying_components + 1) {}

float* Clipper::new_vertex_storage() {
  float* storage = storage_.data() + static_cast<size_t>(storage_used_) * components_;
  ++storage_used_;
  return storage;
}

ClipOutcome Clipper::clip_triangle(const ClipVertex triangle[3], ClipVertex polygon[kMaxClipVertices], int& count) {
  const uint32_t codes[3] = {clip_outcode(triangle[0].position), clip_outcode(triangle[1].position),
                             clip_outcode(triangle[2].position)};
  if ((codes[0] | codes[1] | codes[2]) == 0) {
    std::copy(triangle, triangle + 3, polygon);
    count = 3;
    return ClipOutcome::Inside;
  }
  if ((codes[0] & codes[1] & codes[2]) != 0) {
    count = 0;
    return ClipOutcome::Outside;
  }

  storage_used_ = 0;
  ClipVertex buffers[2][kMaxClipVertices];
  std::copy(triangle, triangle + 3, buffers[0]);
  int in_count = 3;
  int current = 0;
  const uint32_t planes = codes[0] | codes[1] | codes[2];
  for (int plane = 0; plane < kClipPlaneCount; ++plane) {
    if ((planes & (1u << plane)) == 0) continue;
    const ClipVertex* in = buffers[current];
    ClipVertex* out = buffers[1 - current];
    int out_count = 0;
    // Walk the edges from vertex 0 in order, as Mesa's draw clipper does, so
    // the polygon (and so its fan) starts where draw's does.
    for (int i = 0; i < in_count; ++i) {
      const ClipVertex& vertex = in[i];
      const ClipVertex& next = in[(i + 1) % in_count];
      const float distance = plane_distance(plane, vertex.position);
      const float next_distance = plane_distance(plane, next.position);
      const bool inside = distance >= 0.0f;
      const bool next_inside = next_distance >= 0.0f;
      if (inside && out_count < kMaxClipVertices) out[out_count++] = vertex;
      if (inside != next_inside) {
        // Always interpolate from the inside vertex towards the outside one,
        // so an edge shared by two triangles is cut at the same point.
        const ClipVertex& from = inside ? vertex : next;
        const ClipVertex& to = inside ? next : vertex;
        const float from_distance = inside ? distance : next_distance;
        const float to_distance = inside ? next_distance : distance;
        const float t = from_distance / (from_distance - to_distance);
        ClipVertex made;
        made.generated = true;
        made.position = from.position + t * (to.position - from.position);
        if (components_ > 0 && storage_used_ < kMaxGeneratedVertices) {
          float* varyings = new_vertex_storage();
          for (uint32_t c = 0; c < components_; ++c) {
            varyings[c] = from.varyings[c] + t * (to.varyings[c] - from.varyings[c]);
          }
          made.varyings = varyings;
        } else {
          made.varyings = storage_.data();
        }
        if (out_count < kMaxClipVertices) out[out_count++] = made;
      }
    }
    current = 1 - current;
    in_count = out_count;
    if (in_count < 3) {
      count = 0;
      return ClipOutcome::Outside;
    }
  }
  std::copy(buffers[current], buffers[current] + in_count, polygon);
  count = in_count;
  return ClipOutcome::Clipped;
}

ClipOutcome Clipper::clip_line(const ClipVertex line[2], ClipVertex clipped[2]) {
  const uint32_t codes[2] = {clip_outcode(line[0].position), clip_outcode(line[1].position)};
  clipped[0] = line[0];
  clipped[1] = line[1];
  if ((codes[0] | codes[1]) == 0) return ClipOutcome::Inside;
  if ((codes[0] & codes[1]) != 0) return ClipOutcome::Outside;

  // How far each end moves towards the other, as fractions of the line.
  float start_cut = 0.0f, end_cut = 0.0f;
  const uint32_t planes = codes[0] | codes[1];
  for (int plane = 0; plane < kClipPlaneCount; ++plane) {
    if ((planes & (1u << plane)) == 0) continue;
    const float start_distance = plane_distance(plane, line[0].position);
    const float end_distance = plane_distance(plane, line[1].position);
    if (!std::isfinite(start_distance) || !std::isfinite(end_distance)) return ClipOutcome::Outside;
    if (end_distance < 0.0f) end_cut = std::max(end_cut, end_distance / (end_distance - start_distance));
    if (start_distance < 0.0f) start_cut = std::max(start_cut, start_distance / (start_distance - end_distance));
    if (start_cut + end_cut >= 1.0f) return ClipOutcome::Outside;
  }

  storage_used_ = 0;
  for (int end = 0; end < 2; ++end) {
    if (codes[end] == 0) continue;
    const ClipVertex& outside = line[end];
    const ClipVertex& other = line[1 - end];
    const float t = end == 0 ? start_cut : end_cut;
    ClipVertex& made = clipped[end];
    made.generated = true;
    made.position = outside.position + t * (other.position - outside.position);
    if (components_ > 0) {
      float* varyings = new_vertex_storage();
      for (uint32_t c = 0; c < components_; ++c) {
        varyings[c] = outside.varyings[c] + t * (other.varyings[c] - outside.varyings[c]);
      }
      made.varyings = varyings;
    } else {
      made.varyings = storage_.data();
    }
  }
  return ClipOutcome::Clipped;
}

}  // namespace glint
