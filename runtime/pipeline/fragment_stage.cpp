// Fragment stage: interpolation at pixel centres, batched shading.
#include "runtime/pipeline/fragment_stage.h"

#include <algorithm>
#include <bit>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace glint {

bool program_discards(const Program& fragment) {
  return std::any_of(fragment.code.begin(), fragment.code.end(),
                     [](const Instruction& instruction) { return instruction.op == Op::Discard; });
}

bool program_reads_neighbours(const Program& fragment) {
  return std::any_of(fragment.code.begin(), fragment.code.end(), [](const Instruction& instruction) {
    const OpGroup group = op_group(instruction.op);
    return group == OpGroup::Derivative || group == OpGroup::Texture;
  });
}

FragmentStage::FragmentStage(const Program& fragment, const VaryingLayout& layout,
                             const std::vector<UniformAssignment>& uniforms, const ExecutionOptions& options,
                             OutputMerge& merge, RenderStatistics& statistics, int width, int height)
    : program_(fragment),
      layout_(layout),
      options_(options),
      merge_(merge),
      statistics_(statistics),
      width_(width),
      height_(height),
      executor_(fragment) {
  discards_ = program_discards(fragment);
  packable_ = !program_reads_neighbours(fragment);
  color_register_ = fragment.builtins.frag_color != kNoRegister ? fragment.builtins.frag_color
                                                                 : fragment.builtins.frag_data;
  // Inputs nobody interpolates read 0 (gl_PointCoord has no meaning for triangles).
  if (fragment.builtins.point_coord != kNoRegister) {
    executor_.broadcast(fragment.builtins.point_coord, Scalar{0.0f});
    executor_.broadcast(fragment.builtins.point_coord + 1, Scalar{0.0f});
  }
  begin_draw(uniforms, options);
}

void FragmentStage::begin_draw(const std::vector<UniformAssignment>& uniforms, const ExecutionOptions& options) {
  options_ = options;
  for (const UniformAssignment& uniform : uniforms) {
    if (uniform.reg != kNoRegister) executor_.broadcast(uniform.reg, uniform.value);
  }
  early_depth_ = merge_.state().depth_test && !discards_;
  triangle_ = nullptr;
  probe_ = nullptr;
  observer_ = nullptr;
  pending_count_ = 0;
  pending_pixel_count_ = 0;
  run_start_ = 0;
  error_ = ExecutionError{};
}

void FragmentStage::quad(const Quad& quad) {
  if (error_.failed() || triangle_ == nullptr) return;
  if (packs_pixels()) {
    packed_quad(quad);
    return;
  }
  const SetupTriangle& triangle = *triangle_;
  PendingQuad& pending = pending_[pending_count_];
  pending.quad = quad;
  pending.triangle = source_triangle_;

  int columns[4], rows[4];
  for (int lane = 0; lane < 4; ++lane) {
    columns[lane] = quad_lane_x(quad, lane);
    rows[lane] = height_ - 1 - quad_lane_y(quad, lane);
    // Depth is linear in window space; the test sees it clamped to the
    // depth range, as llvmpipe clamps fragment z to the viewport's.
    pending.depth[lane] = std::clamp(triangle.depth.at(columns[lane], rows[lane]), 0.0f, 1.0f);
  }

  pending.probe_record = probe_ ? probe_->begin_fragment(quad, source_triangle_, pending.depth, early_depth_) : -1;
  if (pending.probe_record >= 0) {
    // As load_inputs computes them, for a debugger that shows built-ins the shader does not read.
    float frag_coord[4][4];
    for (int lane = 0; lane < 4; ++lane) {
      frag_coord[lane][0] = static_cast<float>(columns[lane]) + 0.5f;
      frag_coord[lane][1] = static_cast<float>(quad_lane_y(quad, lane)) + 0.5f;
      frag_coord[lane][2] = triangle.depth.at(columns[lane], rows[lane]);
      frag_coord[lane][3] = triangle.inverse_w.at(columns[lane], rows[lane]);
    }
    probe_->built_in_inputs(pending.probe_record, frag_coord, triangle.front_facing);
  }
  if (early_depth_) {
    for (int lane = 0; lane < 4; ++lane) {
      if ((pending.quad.coverage & (1u << lane)) == 0) continue;
      const int x = columns[lane], y = quad_lane_y(quad, lane);
      if (!merge_.depth_passes(x, y, pending.depth[lane])) {
        pending.quad.coverage &= static_cast<uint8_t>(~(1u << lane));
        ++statistics_.fragments_depth_failed;
        if (pending.probe_record >= 0 && (probe_->x() == x && probe_->y() == y)) {
          probe_->depth_tested(pending.probe_record, false);
        }
      } else {
        merge_.write_depth(x, y, pending.depth[lane]);
      }
    }
    // A quad hidden entirely is not shaded at all; partly hidden pixels
    // still run, as helpers, so derivatives keep their neighbours.
    if (pending.quad.coverage == 0) return;
  }

  const int base = pending_count_ * 4;
  for (int lane = 0; lane < 4; ++lane) load_inputs(base + lane, quad_lane_x(quad, lane), quad_lane_y(quad, lane));
  statistics_.varying_components_interpolated += 4ull * layout_.components;
  if (pending.probe_record >= 0) probe_->capture_start(pending.probe_record, executor_, base, pending.quad.coverage,
                                                       options_);

  ++pending_count_;
  if (pending_count_ == kQuadsPerBatch) flush();
}

const ExecutionError& FragmentStage::flush() {
  if (pending_pixel_count_ > 0) flush_pixels();
  if (pending_count_ == 0 || error_.failed()) {
    pending_count_ = 0;
    return error_;
  }
  const int lane_count = pending_count_ * 4;
  const LaneMask present = first_lanes(lane_count);
  InvocationBatch batch;
  if (observer_ != nullptr) {
    batch.executor = &executor_;
    batch.stage = Stage::Fragment;
    batch.mesh = mesh_;
    for (int k = 0; k < pending_count_; ++k) {
      for (int lane = 0; lane < 4; ++lane) {
        const int slot = k * 4 + lane;
        batch.x[slot] = quad_lane_x(pending_[k].quad, lane);
        batch.y[slot] = quad_lane_y(pending_[k].quad, lane);
        batch.triangle[slot] = pending_[k].triangle;
        if (pending_[k].quad.coverage & (1u << lane)) batch.real_lanes |= LaneMask{1} << slot;
      }
    }
    observer_->begin_batch(batch);
  }
  // Only the colour and the discards are read afterwards (a probe's too).
  ExecutionError error = executor_.run_for_outputs(present, options_, observer_);
  if (observer_ != nullptr) observer_->end_batch(batch, error.failed() ? 0 : batch.real_lanes & ~executor_.discarded());
  if (error.failed()) {
    error_ = error;
    pending_count_ = 0;
    return error_;
  }
  const LaneMask discarded = executor_.discarded();
  for (int k = 0; k < pending_count_; ++k) {
    const PendingQuad& pending = pending_[k];
    const int covered = std::popcount(static_cast<unsigned>(pending.quad.coverage));
    statistics_.fragments_shaded += static_cast<uint64_t>(covered);
    statistics_.helper_invocations += static_cast<uint64_t>(4 - covered);
    for (int lane = 0; lane < 4; ++lane) {
      if ((pending.quad.coverage & (1u << lane)) == 0) continue;  // a helper: its outputs are ignored
      const int slot = k * 4 + lane;
      const bool probed = pending.probe_record >= 0 && lane == probe_->fragments()[pending.probe_record].lane;
      if (probed) probe_->shaded(pending.probe_record, executor_, k * 4, color_register_);
      if ((discarded >> slot) & 1u) {
        ++statistics_.fragments_discarded;
        continue;
      }
      if (color_register_ != kNoRegister) statistics_.fragments_non_finite_colour += non_finite_colour(slot);
      const int x = quad_lane_x(pending.quad, lane), y = quad_lane_y(pending.quad, lane);
      if (!early_depth_) {
        if (!merge_.depth_passes(x, y, pending.depth[lane])) {
          ++statistics_.fragments_depth_failed;
          if (probed) probe_->depth_tested(pending.probe_record, false);
          continue;
        }
        merge_.write_depth(x, y, pending.depth[lane]);
      }
      float color[4] = {0.0f, 0.0f, 0.0f, 0.0f};
      if (color_register_ != kNoRegister) {
        for (int c = 0; c < 4; ++c) color[c] = executor_.lanes(color_register_ + c)[slot].f;
      }
      merge_.write_color(x, y, color);
      if (probed) probe_->written(pending.probe_record);
    }
  }
  pending_count_ = 0;
  return error_;
}

// Plane equations are evaluated with fused multiply-adds; without -mfma each
// std::fma is a libm call, so the hot loop also gets a clone for CPUs with
// FMA. Both clones compute the same exactly rounded fma, so images do not change.
__attribute__((target_clones("fma", "default")))
void FragmentStage::load_inputs(int slot, int x, int y) {
  const SetupTriangle& triangle = *triangle_;
  const BuiltinRegisters& builtins = program_.builtins;
  const int row = height_ - 1 - y;
  const float inverse_w = triangle.inverse_w.at(x, row);
  if (builtins.frag_coord != kNoRegister) {
    executor_.lanes(builtins.frag_coord)[slot].f = static_cast<float>(x) + 0.5f;
    executor_.lanes(builtins.frag_coord + 1)[slot].f = static_cast<float>(y) + 0.5f;
    executor_.lanes(builtins.frag_coord + 2)[slot].f = triangle.depth.at(x, row);
    executor_.lanes(builtins.frag_coord + 3)[slot].f = inverse_w;
  }
  if (builtins.front_facing != kNoRegister) {
    executor_.lanes(builtins.front_facing)[slot].i = triangle.front_facing ? 1 : 0;
  }
  const float w = 1.0f / inverse_w;
  for (const VaryingLink& link : layout_.links) {
    for (uint32_t c = 0; c < link.components; ++c) {
      executor_.lanes(link.fragment_register + c)[slot].f = triangle.varyings[link.offset + c].at(x, row) * w;
    }
  }
}

void FragmentStage::begin_triangle(const SetupTriangle& triangle, uint32_t source_triangle, bool outlives_batch) {
  if (pending_pixel_count_ > run_start_) interpolate_run();
  triangle_ = &triangle;
  source_triangle_ = source_triangle;
  if (!packs_pixels()) return;
  if (outlives_batch) {
    run_triangle_ = &triangle;
    return;
  }
  run_copy_.depth = triangle.depth;
  run_copy_.inverse_w = triangle.inverse_w;
  run_copy_.varyings.assign(triangle.varyings.begin(), triangle.varyings.end());
  run_copy_.front_facing = triangle.front_facing;
  run_triangle_ = &run_copy_;
}

// Points and lines arrive as quads; each of a quad's two rows is a span of
// one or two pixels (the lower GL row, lanes 0 and 1, first).
void FragmentStage::packed_quad(const Quad& quad) {
  for (int half = 0; half < 2; ++half) {
    const unsigned row_coverage = (quad.coverage >> (2 * half)) & 3u;
    if (row_coverage == 0) continue;
    const int first_column = quad.x + ((row_coverage & 1u) ? 0 : 1);
    const int last_column = quad.x + ((row_coverage & 2u) ? 1 : 0);
    span(height_ - 1 - (quad.y + half), first_column, last_column);
  }
}

// Only the depth test happens per pixel as a row arrives, since a later
// pixel of the same batch may lie behind this one; the inputs wait for
// interpolate_run.
void FragmentStage::span(int row, int first_column, int last_column) {
  if (error_.failed() || triangle_ == nullptr) return;
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (avx2 && early_depth_) {
    packed_span_avx2(row, first_column, last_column);
    return;
  }
#endif
  packed_span(row, first_column, last_column);
}

#if defined(__x86_64__)

namespace {

// For each 8-bit mask, the lanes whose bit is set, lowest first: the
// permutation that packs the passing pixels of eight to the front.
constexpr auto kPackedLanes = [] {
  struct Table {
    uint8_t lanes[256][8];
  } table{};
  for (int mask = 0; mask < 256; ++mask) {
    int next = 0;
    for (int lane = 0; lane < 8; ++lane) {
      if (mask & (1 << lane)) table.lanes[mask][next++] = static_cast<uint8_t>(lane);
    }
  }
  return table;
}();

}  // namespace

// The same depths as packed_span (fma, then the clamp, NaN kept) and the
// same LEQUAL test, eight pixels at once; the passing ones are packed into
// the batch in row order. Only the early depth test comes here, so the
// test is on.
__attribute__((target("avx2,fma")))
void FragmentStage::packed_span_avx2(int row, int first_column, int last_column) {
  const int y = height_ - 1 - row;
  float* depth_row = merge_.depth_row(row);
  const bool write = merge_.state().depth_write;
  const PlaneEquation plane = run_triangle_->depth;
  const __m256 dadx = _mm256_set1_ps(plane.dadx), dady = _mm256_set1_ps(plane.dady), a0 = _mm256_set1_ps(plane.a0);
  const __m256 row_value = _mm256_set1_ps(static_cast<float>(row));
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  const __m256i lane_offsets = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i y_value = _mm256_set1_epi32(y);
  // Members in locals: the vector stores may alias anything, which would
  // otherwise reload them on every eight pixels.
  int pending = pending_pixel_count_;
  uint64_t failed = 0;
  int32_t* const pixel_x = pixel_x_;
  int32_t* const pixel_y = pixel_y_;
  float* const pixel_depth = pixel_depth_;
  for (int x = first_column; x <= last_column;) {
    const int count = std::min({8, kBatchLanes - pending, last_column - x + 1});
    const __m256i columns = _mm256_add_epi32(_mm256_set1_epi32(x), lane_offsets);
    const __m256i in_span = _mm256_cmpgt_epi32(_mm256_set1_epi32(count), lane_offsets);
    __m256 depth = _mm256_fmadd_ps(dady, row_value, _mm256_fmadd_ps(dadx, _mm256_cvtepi32_ps(columns), a0));
    // std::clamp(depth, 0, 1): below 0 becomes 0, above 1 becomes 1, NaN and -0 stay.
    depth = _mm256_blendv_ps(depth, zero, _mm256_cmp_ps(depth, zero, _CMP_LT_OQ));
    depth = _mm256_blendv_ps(depth, one, _mm256_cmp_ps(one, depth, _CMP_LT_OQ));
    const __m256 stored = _mm256_maskload_ps(depth_row + x, in_span);
    const __m256 passes = _mm256_and_ps(_mm256_cmp_ps(depth, stored, _CMP_LE_OQ), _mm256_castsi256_ps(in_span));
    if (write) _mm256_maskstore_ps(depth_row + x, _mm256_castps_si256(passes), depth);
    const int passed_mask = _mm256_movemask_ps(passes);
    const int passed = __builtin_popcount(static_cast<unsigned>(passed_mask));
    failed += static_cast<uint64_t>(count - passed);
    const __m256i order = _mm256_cvtepu8_epi32(_mm_loadl_epi64(
        reinterpret_cast<const __m128i*>(kPackedLanes.lanes[passed_mask])));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(pixel_x + pending), _mm256_permutevar8x32_epi32(columns, order));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(pixel_y + pending), y_value);
    _mm256_storeu_ps(pixel_depth + pending, _mm256_permutevar8x32_ps(depth, order));
    pending += passed;
    x += count;
    if (pending == kBatchLanes) {
      pending_pixel_count_ = pending;
      flush_pixels();
      pending = pending_pixel_count_;
    }
  }
  pending_pixel_count_ = pending;
  statistics_.fragments_depth_failed += failed;
}
#endif

// Depths a batch's room at a time, so the x86-64-v3 clone computes eight at
// once, then the depth test pixel by pixel in the row's order.
__attribute__((target_clones("arch=x86-64-v3", "default")))
void FragmentStage::packed_span(int row, int first_column, int last_column) {
  const int y = height_ - 1 - row;
  const float row_value = static_cast<float>(row);
  const PlaneEquation plane = run_triangle_->depth;
  alignas(64) float depths[kBatchLanes];
  for (int x = first_column; x <= last_column;) {
    const int count = std::min(kBatchLanes - pending_pixel_count_, last_column - x + 1);
    for (int i = 0; i < count; ++i) {
      const float depth = std::fma(plane.dady, row_value, std::fma(plane.dadx, static_cast<float>(x + i), plane.a0));
      // Clamped to the depth range, as in the quad path.
      depths[i] = std::clamp(depth, 0.0f, 1.0f);
    }
    for (int i = 0; i < count; ++i) {
      if (early_depth_) {
        if (!merge_.depth_passes(x + i, y, depths[i])) {
          ++statistics_.fragments_depth_failed;
          continue;
        }
        merge_.write_depth(x + i, y, depths[i]);
      }
      const int slot = pending_pixel_count_++;
      pixel_x_[slot] = x + i;
      pixel_y_[slot] = y;
      pixel_depth_[slot] = depths[i];
    }
    x += count;
    if (pending_pixel_count_ == kBatchLanes) flush_pixels();
  }
}

// The same plane evaluations as load_inputs, in the same order, so the
// inputs are bit for bit those of the quad path; the x86-64-v3 clone does
// eight pixels at a time with fused multiply-adds.
__attribute__((target_clones("arch=x86-64-v3", "default")))
void FragmentStage::interpolate_run() {
  const int first = run_start_, end = pending_pixel_count_;
  run_start_ = end;
  const BuiltinRegisters& builtins = program_.builtins;
  alignas(64) float columns[kBatchLanes], rows[kBatchLanes], w[kBatchLanes], inverse_w[kBatchLanes];
  for (int slot = first; slot < end; ++slot) {
    columns[slot] = static_cast<float>(pixel_x_[slot]);
    rows[slot] = static_cast<float>(height_ - 1 - pixel_y_[slot]);
  }
  const PlaneEquation inverse_w_plane = run_triangle_->inverse_w;
  for (int slot = first; slot < end; ++slot) {
    inverse_w[slot] = std::fma(inverse_w_plane.dady, rows[slot],
                               std::fma(inverse_w_plane.dadx, columns[slot], inverse_w_plane.a0));
    w[slot] = 1.0f / inverse_w[slot];
  }
  if (builtins.frag_coord != kNoRegister) {
    float* frag_x = &executor_.lanes(builtins.frag_coord)[0].f;
    float* frag_y = &executor_.lanes(builtins.frag_coord + 1)[0].f;
    float* frag_z = &executor_.lanes(builtins.frag_coord + 2)[0].f;
    float* frag_w = &executor_.lanes(builtins.frag_coord + 3)[0].f;
    const PlaneEquation depth_plane = run_triangle_->depth;
    for (int slot = first; slot < end; ++slot) {
      frag_x[slot] = columns[slot] + 0.5f;
      frag_y[slot] = static_cast<float>(pixel_y_[slot]) + 0.5f;
      frag_z[slot] = std::fma(depth_plane.dady, rows[slot], std::fma(depth_plane.dadx, columns[slot], depth_plane.a0));
      frag_w[slot] = inverse_w[slot];
    }
  }
  if (builtins.front_facing != kNoRegister) {
    Scalar* facing = executor_.lanes(builtins.front_facing);
    for (int slot = first; slot < end; ++slot) facing[slot].i = run_triangle_->front_facing ? 1 : 0;
  }
  for (const VaryingLink& link : layout_.links) {
    for (uint32_t c = 0; c < link.components; ++c) {
      const PlaneEquation plane = run_triangle_->varyings[link.offset + c];
      float* out = &executor_.lanes(link.fragment_register + c)[0].f;
      for (int slot = first; slot < end; ++slot) {
        out[slot] = std::fma(plane.dady, rows[slot], std::fma(plane.dadx, columns[slot], plane.a0)) * w[slot];
      }
    }
  }
  statistics_.varying_components_interpolated += static_cast<uint64_t>(end - first) * layout_.components;
}

void FragmentStage::flush_pixels() {
  if (pending_pixel_count_ > run_start_) interpolate_run();
  const int count = pending_pixel_count_;
  pending_pixel_count_ = 0;
  run_start_ = 0;
  if (count == 0 || error_.failed()) return;
  const LaneMask present = first_lanes(count);
  InvocationBatch batch;
  if (observer_ != nullptr) {
    batch.executor = &executor_;
    batch.stage = Stage::Fragment;
    batch.mesh = mesh_;
    batch.real_lanes = present;
    std::copy(pixel_x_, pixel_x_ + count, batch.x);
    std::copy(pixel_y_, pixel_y_ + count, batch.y);
    observer_->begin_batch(batch);
  }
  const ExecutionError error = executor_.run_for_outputs(present, options_, observer_);
  if (observer_ != nullptr) observer_->end_batch(batch, error.failed() ? 0 : present & ~executor_.discarded());
  if (error.failed()) {
    error_ = error;
    return;
  }
  const LaneMask discarded = executor_.discarded();
  statistics_.fragments_shaded += static_cast<uint64_t>(count);
  const Scalar* color_lanes[4] = {};
  if (color_register_ != kNoRegister) {
    for (int c = 0; c < 4; ++c) color_lanes[c] = executor_.lanes(color_register_ + c);
  }
  if (early_depth_ && discarded == 0 && color_register_ != kNoRegister && merge_.writes_plain_color()) {
    // The common case: every pixel is written, so the clamp runs over the
    // whole batch several lanes at a time.
    statistics_.fragments_non_finite_colour += merge_.write_colors(count, color_lanes, pixel_x_, pixel_y_);
    return;
  }
  for (int slot = 0; slot < count; ++slot) {
    if ((discarded >> slot) & 1u) {
      ++statistics_.fragments_discarded;
      continue;
    }
    if (color_register_ != kNoRegister) statistics_.fragments_non_finite_colour += non_finite_colour(slot);
    const int x = pixel_x_[slot], y = pixel_y_[slot];
    if (!early_depth_) {
      if (!merge_.depth_passes(x, y, pixel_depth_[slot])) {
        ++statistics_.fragments_depth_failed;
        continue;
      }
      merge_.write_depth(x, y, pixel_depth_[slot]);
    }
    float color[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    if (color_register_ != kNoRegister) {
      for (int c = 0; c < 4; ++c) color[c] = color_lanes[c][slot].f;
    }
    merge_.write_color(x, y, color);
  }
}

}  // namespace glint
