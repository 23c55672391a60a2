// Clipper: cuts triangles against the view volume in homogeneous clip
// space, as Mesa's draw module does for llvmpipe.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace glint {

// A vertex in clip space with its varyings (`components` floats).
struct ClipVertex {
  glm::vec4 position{0.0f};
  const float* varyings = nullptr;
  // True for a vertex the clipper made. Mesa's draw clipper computes their
  // window coordinates in C (assumed unfused), while the vertex shader's
  // own code uses a multiply-add; the difference is at most one rounding.
  bool generated = false;
};

// Planes of the view volume, in the order they are clipped against.
enum ClipPlane : uint32_t {
  kClipRight = 1u << 0,   // x <= w
  kClipLeft = 1u << 1,    // -w <= x
  kClipTop = 1u << 2,     // y <= w
  kClipBottom = 1u << 3,  // -w <= y
  kClipNear = 1u << 4,    // -w <= z
  kClipFar = 1u << 5,     // z <= w
  kClipMinimumW = 1u << 6,  // w >= kMinimumClipW, so the divide by w stays finite
};
constexpr int kClipPlaneCount = 7;
constexpr float kMinimumClipW = 1e-6f;
// Each plane can add one vertex to a convex polygon.
constexpr int kMaxClipVertices = 3 + kClipPlaneCount;

// The planes a clip-space position lies outside of.
uint32_t clip_outcode(const glm::vec4& position);

enum class ClipOutcome : uint8_t { Inside, Clipped, Outside };

class Clipper {
 public:
  explicit Clipper(uint32_t varying_components);

  // Clips one triangle. `polygon` receives a convex polygon, in the input's
  // winding, of `count` vertices (3 when Inside); its generated vertices
  // point into the clipper's storage, valid until the next call. Varyings
  // of new vertices are interpolated linearly in clip space (which is
  // perspective-correct, as the GL spec §2.13 requires).
  ClipOutcome clip_triangle(const ClipVertex triangle[3], ClipVertex polygon[kMaxClipVertices], int& count);

  // Clips one line as Mesa's draw clipper does (do_clip_line): an end
  // outside some planes moves towards the other end by the largest of
  // their crossing parameters. `clipped` receives the two ends in order;
  // generated ends point into the clipper's storage, valid until the next
  // call. A point needs no clipper: it is drawn only when clip_outcode of
  // its centre is 0 (GL ES 2.0 §2.13; llvmpipe has no guard band for
  // points on a desktop context).
  ClipOutcome clip_line(const ClipVertex line[2], ClipVertex clipped[2]);

 private:
  float* new_vertex_storage();

  uint32_t components_;
  std::vector<float> storage_;  // room for every vertex one triangle can generate
  int storage_used_ = 0;
};

}  // namespace glint
