// Line setup as llvmpipe's lp_setup_line.c does it for non-rectangular
// (aliased, one pixel wide) lines, and the draw call of Points and Line
// meshes: primitive assembly, clipping, setup, rasterization, sharing the
// vertex stage, fragment stage and output merge of triangles.
#include <algorithm>
#include <climits>
#include <cmath>
#include <string>
#include <utility>

#include "runtime/clipper.h"
#include "runtime/fragment_stage.h"
#include "runtime/output_merge.h"
#include "runtime/pixel_history.h"
#include "runtime/primitives.h"
#include "runtime/texture.h"
#include "runtime/uniforms.h"
#include "runtime/vertex_stage.h"

namespace glint {

namespace {

constexpr float kPixelOffset = 0.5f;

// util_iround as llvmpipe's C setup code uses it (see point_rasterizer.cpp).
int32_t round_to_subpixel(float value) {
  const float scaled = static_cast<float>(kSubpixelOne) * value;
  if (std::isnan(scaled)) return INT_MIN;
  const float limited = std::clamp(scaled, -1073741824.0f, 1073741824.0f);
  return limited >= 0.0f ? static_cast<int32_t>(limited + 0.5f) : static_cast<int32_t>(limited - 0.5f);
}

float fraction(float value) { return value - std::floor(value); }

bool non_negative(float value) { return value >= 0.0f; }

// llvmpipe's linear_coef: a plane through the two ends' values, sloped
// along the line only ("the preferred wide-lines formula"), in float
// arithmetic without fused multiply-adds, as its C code is compiled.
PlaneEquation line_plane(float a1, float a2, const WindowVertex& v1, float dx, float dy, float inverse_area) {
  PlaneEquation plane;
  const float da21 = a1 - a2;
  plane.dadx = da21 * dx * inverse_area;
  plane.dady = da21 * dy * inverse_area;
  plane.a0 = a1 - (plane.dadx * (v1.x - kPixelOffset) + plane.dady * (v1.y - kPixelOffset));
  return plane;
}

}  // namespace

bool setup_line(const WindowVertex& v1_in, const WindowVertex& v2_in, int width, int height,
                uint32_t varying_components, SetupPrimitive& line) {
  const WindowVertex* v1 = &v1_in;
  const WindowVertex* v2 = &v2_in;
  const float dx = v1->x - v2->x;
  const float dy = v1->y - v2->y;
  const float area = dx * dx + dy * dy;
  if (area == 0.0f || !std::isfinite(area)) return false;
  const float inverse_area = 1.0f / area;
  float slope_dx = dx, slope_dy = dy;

  // The diamond-exit rule: a line covers a pixel when it leaves the
  // pixel's diamond, so each end is moved by up to half a pixel along the
  // major axis to include or exclude the end pixel, then the line is drawn
  // as a one-pixel-wide parallelogram with the triangle fill convention.
  float x1diff = v1->x - std::floor(v1->x) - 0.5f;
  float y1diff = v1->y - std::floor(v1->y) - 0.5f;
  float x2diff = v2->x - std::floor(v2->x) - 0.5f;
  float y2diff = v2->y - std::floor(v2->y) - 0.5f;
  const int32_t half_width = static_cast<int32_t>(kSubpixelOne) / 2;
  float x_offset = 0, y_offset = 0, x_offset_end = 0, y_offset_end = 0;
  int64_t x[4], y[4];

  if (std::fabs(dx) >= std::fabs(dy)) {
    const float dydx = dy / dx;
    if (y2diff == -0.5f && dy < 0.0f) y2diff = 0.5f;
    bool draw_start, draw_end;
    if (std::fabs(x1diff) + std::fabs(y1diff) < 0.5f) {
      draw_start = true;
    } else if (non_negative(x1diff) == non_negative(-dx)) {
      draw_start = false;
    } else if (non_negative(-y1diff) != non_negative(dy)) {
      draw_start = true;
    } else {
      const float crossing = fraction(v1->y) + x1diff * dydx;
      draw_start = crossing < 1.0f && crossing > 0.0f;
    }
    if (std::fabs(x2diff) + std::fabs(y2diff) < 0.5f) {
      draw_end = false;
    } else if (non_negative(x2diff) != non_negative(-dx)) {
      draw_end = false;
    } else if (non_negative(-y2diff) == non_negative(dy)) {
      draw_end = true;
    } else {
      const float crossing = fraction(v2->y) + x2diff * dydx;
      draw_end = crossing < 1.0f && crossing > 0.0f;
    }
    slope_dx = dx * (1.0f + dydx * dydx);
    slope_dy = 0.0f;
    if (dx < 0.0f) {
      std::swap(v1, v2);
      if ((x1diff <= 0.0f) != draw_start) {
        x_offset_end = -x1diff - 0.5f;
        y_offset_end = x_offset_end * dydx;
      }
      if ((x2diff > 0.0f) != draw_end) {
        x_offset = -x2diff - 0.5f;
        y_offset = x_offset * dydx;
      }
    } else {
      if ((x1diff > 0.0f) != draw_start) {
        x_offset = -x1diff + 0.5f;
        y_offset = x_offset * dydx;
      }
      if ((x2diff <= 0.0f) != draw_end) {
        x_offset_end = -x2diff + 0.5f;
        y_offset_end = x_offset_end * dydx;
      }
    }
    x[0] = round_to_subpixel(v1->x + x_offset - kPixelOffset);
    x[1] = round_to_subpixel(v2->x + x_offset_end - kPixelOffset);
    x[2] = x[1];
    x[3] = x[0];
    y[0] = int64_t{round_to_subpixel(v1->y + y_offset - kPixelOffset)} - half_width;
    y[1] = int64_t{round_to_subpixel(v2->y + y_offset_end - kPixelOffset)} - half_width;
    y[2] = y[1] + 2 * half_width;
    y[3] = y[0] + 2 * half_width;
  } else {
    const float dxdy = dx / dy;
    if (x2diff == -0.5f && dx < 0.0f) x2diff = 0.5f;
    bool draw_start, draw_end;
    if (std::fabs(x1diff) + std::fabs(y1diff) < 0.5f) {
      draw_start = true;
    } else if (non_negative(-y1diff) == non_negative(dy)) {
      draw_start = false;
    } else if (non_negative(x1diff) != non_negative(-dx)) {
      draw_start = true;
    } else {
      const float crossing = fraction(v1->x) + y1diff * dxdy;
      draw_start = crossing < 1.0f && crossing > 0.0f;
    }
    if (std::fabs(x2diff) + std::fabs(y2diff) < 0.5f) {
      draw_end = false;
    } else if (non_negative(-y2diff) != non_negative(dy)) {
      draw_end = false;
    } else if (non_negative(x2diff) == non_negative(-dx)) {
      draw_end = true;
    } else {
      const float crossing = fraction(v2->x) + y2diff * dxdy;
      draw_end = crossing < 1.0f && crossing >= 0.0f;
    }
    slope_dx = 0.0f;
    slope_dy = dy * (1.0f + dxdy * dxdy);
    // Window framebuffers use the bottom-edge rule (see setup.h).
    if (dy > 0.0f) {
      std::swap(v1, v2);
      if ((y1diff >= 0.0f) != draw_start) {
        y_offset_end = -y1diff + 0.5f;
        x_offset_end = y_offset_end * dxdy;
      }
      if ((y2diff < 0.0f) != draw_end) {
        y_offset = -y2diff + 0.5f;
        x_offset = y_offset * dxdy;
      }
    } else {
      if ((y1diff < 0.0f) != draw_start) {
        y_offset = -y1diff - 0.5f;
        x_offset = y_offset * dxdy;
      }
      if ((y2diff >= 0.0f) != draw_end) {
        y_offset_end = -y2diff - 0.5f;
        x_offset_end = y_offset_end * dxdy;
      }
    }
    x[0] = int64_t{round_to_subpixel(v1->x + x_offset - kPixelOffset)} - half_width;
    x[1] = int64_t{round_to_subpixel(v2->x + x_offset_end - kPixelOffset)} - half_width;
    x[2] = x[1] + 2 * half_width;
    x[3] = x[0] + 2 * half_width;
    y[0] = round_to_subpixel(v1->y + y_offset - kPixelOffset);
    y[1] = round_to_subpixel(v2->y + y_offset_end - kPixelOffset);
    y[2] = y[1];
    y[3] = y[0];
  }

  // llvmpipe's bounding box with the bottom-edge rule's adjustment.
  const int64_t min_x = std::min({x[0], x[1], x[2], x[3]}), max_x = std::max({x[0], x[1], x[2], x[3]});
  const int64_t min_y = std::min({y[0], y[1], y[2], y[3]}), max_y = std::max({y[0], y[1], y[2], y[3]});
  const int64_t first_column = (min_x + kSubpixelOne - 1) >> kSubpixelBits;
  const int64_t last_column = ((max_x + kSubpixelOne - 1) >> kSubpixelBits) - 1;
  const int64_t first_row = (min_y + kSubpixelOne) >> kSubpixelBits;
  const int64_t last_row = ((max_y + kSubpixelOne) >> kSubpixelBits) - 1;
  line.first_column = static_cast<int>(std::max<int64_t>(first_column, 0));
  line.last_column = static_cast<int>(std::min<int64_t>(last_column, width - 1));
  line.first_row = static_cast<int>(std::max<int64_t>(first_row, 0));
  line.last_row = static_cast<int>(std::min<int64_t>(last_row, height - 1));
  if (line.first_column > line.last_column || line.first_row > line.last_row) return false;

  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    const int64_t dcdx = y[i] - y[j];
    const int64_t dcdy = x[i] - x[j];
    EdgeFunction& edge = line.edges[i];
    edge.c = dcdx * x[i] - dcdy * y[i];
    // The triangle fill convention: left edges, and bottom edges in GL's
    // y-up sense, are in.
    if (dcdx < 0 || (dcdx == 0 && dcdy < 0)) edge.c += 1;
    edge.step_x = dcdx * kSubpixelOne;
    edge.step_y = dcdy * kSubpixelOne;
  }

  // Plane equations from the ends as submitted (llvmpipe keeps its
  // coefficient inputs in the original order when it swaps the ends).
  SetupTriangle& attributes = line.attributes;
  attributes.front_facing = true;
  attributes.depth = line_plane(v1_in.z, v2_in.z, v1_in, slope_dx, slope_dy, inverse_area);
  attributes.inverse_w = line_plane(v1_in.inverse_w, v2_in.inverse_w, v1_in, slope_dx, slope_dy, inverse_area);
  attributes.varyings.resize(varying_components);
  for (uint32_t c = 0; c < varying_components; ++c) {
    attributes.varyings[c] = line_plane(v1_in.varyings[c] * v1_in.inverse_w, v2_in.varyings[c] * v2_in.inverse_w,
                                        v1_in, slope_dx, slope_dy, inverse_area);
  }
  return true;
}

namespace {

// The vertex numbers of the primitives a mesh draws, as GL assembles them
// (GL ES 2.0 §2.6.1): each point, each pair, each strip step and the loop's
// closing segment.
std::vector<uint32_t> primitive_vertices(const Geometry& geometry, PrimitiveKind kind, uint32_t& per_primitive) {
  const bool indexed = !geometry.index.empty();
  const size_t count = indexed ? geometry.index.size() : geometry.vertex_count;
  const auto vertex = [&](size_t i) { return indexed ? geometry.index[i] : static_cast<uint32_t>(i); };
  std::vector<uint32_t> vertices;
  per_primitive = kind == PrimitiveKind::Points ? 1 : 2;
  switch (kind) {
    case PrimitiveKind::Points:
      for (size_t i = 0; i < count; ++i) vertices.push_back(vertex(i));
      break;
    case PrimitiveKind::Lines:
      for (size_t i = 0; i + 1 < count; i += 2) {
        vertices.push_back(vertex(i));
        vertices.push_back(vertex(i + 1));
      }
      break;
    case PrimitiveKind::LineStrip:
    case PrimitiveKind::LineLoop:
      for (size_t i = 0; i + 1 < count; ++i) {
        vertices.push_back(vertex(i));
        vertices.push_back(vertex(i + 1));
      }
      if (kind == PrimitiveKind::LineLoop && count >= 2) {
        vertices.push_back(vertex(count - 1));
        vertices.push_back(vertex(0));
      }
      break;
    case PrimitiveKind::Triangles:
      break;
  }
  return vertices;
}

}  // namespace

// Declared in primitives.h for the reference driver too, so both sides
// draw a PointsMaterial at the same size.
void set_points_scale(const Program& vertex, const Material& material, int height,
                      std::vector<UniformAssignment>& uniforms) {
  if (material.type != "PointsMaterial") return;
  for (const Variable& uniform : vertex.uniforms) {
    if (uniform.name != "scale" || uniform.first_register == kNoRegister) continue;
    for (UniformAssignment& assignment : uniforms) {
      if (assignment.reg == uniform.first_register) assignment.value.f = static_cast<float>(height) * 0.5f;
    }
  }
}

ExecutionError draw_points_or_lines(const Mesh& mesh, const Camera& camera, const MeshPrograms& programs,
                                    const RenderOptions& options, RenderResult& result) {
  const Program& vertex = *programs.vertex;
  const Program& fragment = *programs.fragment;
  const Geometry& geometry = *mesh.geometry;
  const Material& material = *mesh.material;
  std::vector<std::string>& warnings = result.warnings;
  const int width = result.frame.width, height = result.frame.height;
  const bool points = mesh.primitive == PrimitiveKind::Points;

  const MeshTransforms transforms = mesh_transforms(mesh, camera);
  std::vector<UniformAssignment> vertex_uniforms = resolve_uniforms(vertex, material, transforms, warnings);
  const std::vector<UniformAssignment> fragment_uniforms = resolve_uniforms(fragment, material, transforms, warnings);
  set_points_scale(vertex, material, height, vertex_uniforms);
  const VaryingLayout layout = link_varyings(vertex, fragment, warnings);
  if (fragment.builtins.frag_color == kNoRegister && fragment.builtins.frag_data == kNoRegister) {
    warnings.push_back("the fragment shader writes neither gl_FragColor nor gl_FragData; colour is not written");
  }

  // gl_PointSize rides behind the varyings out of the vertex stage, and
  // gl_PointCoord behind them into the fragment stage, as two more planes.
  VaryingLayout vertex_layout = layout;
  const bool reads_point_size = points && vertex.builtins.point_size != kNoRegister;
  if (reads_point_size) {
    VaryingLink size;
    size.name = "gl_PointSize";
    size.vertex_register = vertex.builtins.point_size;
    size.components = 1;
    size.offset = layout.components;
    vertex_layout.links.push_back(size);
    vertex_layout.components += 1;
  }
  VaryingLayout fragment_layout = layout;
  uint32_t point_coord_offset = kNoRegister;
  if (points && fragment.builtins.point_coord != kNoRegister) {
    VaryingLink coord;
    coord.name = "gl_PointCoord";
    coord.fragment_register = fragment.builtins.point_coord;
    coord.components = 2;
    coord.offset = layout.components;
    point_coord_offset = coord.offset;
    fragment_layout.links.push_back(coord);
  }

  ExecutionOptions vertex_execution = options.execution, fragment_execution = options.execution;
  vertex_execution.textures = bind_textures(vertex, material, warnings);
  fragment_execution.textures = bind_textures(fragment, material, warnings);

  ShadedVertices shaded;
  ExecutionError error =
      run_vertex_stage(vertex, geometry, vertex_uniforms, vertex_layout, vertex_execution, shaded, warnings);
  result.statistics.vertices_shaded += shaded.positions.size();
  if (error.failed()) return error;

  OutputMerge merge(result.frame, merge_state(material));
  FragmentStage fragments(fragment, fragment_layout, fragment_uniforms, fragment_execution, merge, result.statistics,
                          width, height);
  fragments.set_probe(options.probe);
  const PixelRegion whole{0, width - 1, 0, height - 1};
  const Viewport viewport{width, height};
  Clipper clipper(layout.components);
  SetupPrimitive primitive;

  uint32_t per_primitive = 1;
  const std::vector<uint32_t> vertices = primitive_vertices(geometry, mesh.primitive, per_primitive);
  for (size_t first = 0; first + per_primitive <= vertices.size() && !fragments.error().failed();
       first += per_primitive) {
    ClipVertex ends[2];
    bool valid = true;
    for (uint32_t k = 0; k < per_primitive; ++k) {
      const uint32_t id = vertices[first + k];
      const uint32_t slot = shaded.slot_of(id);
      if (slot == kNotShaded) {
        valid = false;
        break;
      }
      ends[k].position = shaded.positions[slot];
      ends[k].varyings = shaded.varyings_of(slot);
    }
    if (!valid) continue;
    ++result.statistics.triangles_in;
    const uint32_t primitive_number = static_cast<uint32_t>(first / per_primitive);

    bool drawn = false;
    if (points) {
      if (clip_outcode(ends[0].position) != 0) continue;
      WindowVertex window = viewport.to_window(ends[0].position, true);
      window.varyings = ends[0].varyings;
      // A shader that never writes gl_PointSize gets GL's default size 1.
      const float size = reads_point_size ? ends[0].varyings[layout.components] : 1.0f;
      drawn = setup_point(window, size, width, height, layout.components, point_coord_offset, primitive);
    } else {
      ClipVertex clipped[2];
      const ClipOutcome outcome = clipper.clip_line(ends, clipped);
      if (outcome == ClipOutcome::Outside) continue;
      if (outcome == ClipOutcome::Clipped) ++result.statistics.triangles_clipped;
      WindowVertex window[2];
      for (int k = 0; k < 2; ++k) {
        window[k] = viewport.to_window(clipped[k].position, !clipped[k].generated);
        window[k].varyings = clipped[k].varyings;
      }
      drawn = setup_line(window[0], window[1], width, height, layout.components, primitive);
    }
    if (!drawn) continue;
    fragments.begin_triangle(primitive.attributes, primitive_number);
    rasterize_primitive(primitive, height, whole, fragments);
  }
  return fragments.flush();
}

}  // namespace glint
