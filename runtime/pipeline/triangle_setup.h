// Triangle setup: perspective divide and viewport transform, snapping to
// llvmpipe's fixed-point grid, facing and culling, edge equations, and the
// plane equations of depth, 1/w and varying/w.
//
// Internally setup works, as llvmpipe does, in a y-down window space
// ("rows": row 0 at the top), because Mesa's state tracker flips window
// system framebuffers upside down and llvmpipe rasterizes that. Everything
// that leaves the rasterizer is converted back to GL window coordinates.
#pragma once

#include <cmath>
#include <algorithm>
#include <climits>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "runtime/pipeline/clipper.h"
#include "runtime/pipeline/viewport.h"
#include "runtime/scene.h"

namespace glint {

// 8 sub-pixel bits, as llvmpipe's FIXED_ORDER.
constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixelOne = int64_t{1} << kSubpixelBits;

// An edge function on the pixel grid: the pixel in column x, row y (y-down)
// is inside when c - step_x * x + step_y * y > 0 (llvmpipe's lp_rast_plane).
struct EdgeFunction {
  int64_t c = 0;
  int64_t step_x = 0;
  int64_t step_y = 0;
  int64_t at(int x, int row) const { return c - step_x * x + step_y * row; }
};

// An attribute over the triangle, at pixel (x, row): a0 + dadx x + dady row.
// Evaluating at integer pixel indices samples the pixel centre, since the
// plane is set up with llvmpipe's half-pixel offset.
struct PlaneEquation {
  float a0 = 0, dadx = 0, dady = 0;
  float at(int x, int row) const {
    return std::fma(dady, static_cast<float>(row), std::fma(dadx, static_cast<float>(x), a0));
  }
};

struct SetupTriangle {
  EdgeFunction edges[3];
  int first_column = 0, last_column = -1;  // inclusive pixel bounds, inside the framebuffer
  int first_row = 0, last_row = -1;        // rows, y-down
  bool front_facing = true;
  PlaneEquation depth;
  PlaneEquation inverse_w;
  std::vector<PlaneEquation> varyings;  // varying / w, one per component
};

// GL ES 2.0 §3.5.1 culling, with three.js r92's state: CULL_FACE(BACK)
// unless DoubleSide, and frontFace CW when the material is BackSide or the
// world matrix mirrors (WebGLState.setMaterial's frontFaceCW), but not both.
struct FaceState {
  bool cull_back = true;
  bool front_face_clockwise = false;
};
FaceState face_state(Side side, bool mirrored_world);

enum class SetupOutcome : uint8_t { Drawn, Culled, Degenerate, Outside };

class TriangleSetup {
 public:
  TriangleSetup(int width, int height, uint32_t varying_components);

  // Sets up the triangle (v0, v1, v2) in submission order.
  SetupOutcome setup(const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2,
                     const FaceState& faces, SetupTriangle& triangle) const;

 private:
  int width_, height_;
  uint32_t components_;
};

// llvmpipe's snap: subtract the half-pixel centre, scale by 256, round to
// nearest even (what SSE's cvtps2dq does in the default rounding mode).
int32_t snap_to_subpixel(float window_coordinate);

// llvmpipe's subpixel_snap for points and lines: util_iround, which on
// x86-64 rounds half away from zero in float arithmetic (not the
// round-to-even of triangle setup's vector code). NaN becomes INT_MIN, as
// the truncating conversion gives.
inline int32_t round_to_subpixel(float value) {
  const float scaled = static_cast<float>(kSubpixelOne) * value;
  if (std::isnan(scaled)) return INT_MIN;
  const float limited = std::clamp(scaled, -1073741824.0f, 1073741824.0f);
  return limited >= 0.0f ? static_cast<int32_t>(limited + 0.5f) : static_cast<int32_t>(limited - 0.5f);
}

}  // namespace glint
