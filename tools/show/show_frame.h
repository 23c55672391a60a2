// glint render --show: one observed draw of the scene with every material's
// fragment shader probed (tools/show/show_probe.h), read back per fragment
// at the end of its batch: the value exactly as the shader computed it
// (unclamped, NaN and Inf kept), whether it reached the statement, and
// whether it was discarded.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "interp/dynamic_checks.h"
#include "tools/show/show_probe.h"

namespace glint {

enum class ShowState : uint8_t {
  Background,  // no fragment
  Value,       // reached the statement at least once: `value` is its last value there
  NotReached,  // the fragment never ran the statement
  // It ran the statement, but the value read a variable its path never
  // assigned (GLSL ES 1.00 §4.5.3: undefined), so what the register holds
  // is another fragment's leftover.
  NotAssigned,
  Discarded,   // the fragment was discarded
};

// The first non-finite float a fragment's shader produced, for --map ub.
enum class NonFinite : uint8_t { None, Nan, PositiveInfinity, NegativeInfinity };

// Laid out in 40 bytes: a frame holds one per pixel and clears them all for every draw.
struct ShowSample {
  float value[4] = {0, 0, 0, 0};
  uint64_t steps = 0;                      // ShowWatch::steps: instructions the fragment's lane executed
  uint32_t executions = 0;                 // times the fragment ran the statement
  // ShowWatch::undefined_behaviour: the first undefined behaviour or
  // non-finite value the checker saw, in execution order, and its line.
  uint32_t hit_line = 0;
  ShowState state = ShowState::Background;
  NonFinite non_finite = NonFinite::None;  // ShowWatch::undefined_behaviour
  Op non_finite_op = Op::Nop;              // the op that produced it
  bool hit = false;
  CheckKind hit_kind = CheckKind::NanOrInf;
};
static_assert(sizeof(ShowSample) <= 40, "a frame of samples is cleared for every draw");

// The whole frame's samples. Where several fragments land on one pixel the
// last one shaded that was not discarded is kept: with an early depth test
// (a shader without discard) that is the one the image shows.
struct ShowFrame {
  int width = 0, height = 0;
  ShowType type;
  std::vector<ShowSample> samples;  // per pixel, image rows (row 0 the top)
  std::vector<uint32_t> fragments;  // fragments shaded per pixel (helpers not counted)
  const ShowSample& at(int x, int y) const { return samples[static_cast<size_t>(y) * width + x]; }
  // What the frame cannot vouch for, in a sentence each.
  std::vector<std::string> notes;
};

// What --json prints: the statistics of the shown value over the fragments
// that reached the statement, each component of a vector counted.
struct ShowStatistics {
  double min = 0, max = 0, mean = 0;  // over finite components; 0 when there are none
  uint64_t finite = 0, nan = 0, positive_infinity = 0, negative_infinity = 0;
  uint64_t fragments = 0;  // pixels with a value
  uint64_t not_reached = 0, not_assigned = 0, discarded = 0;
};

ShowStatistics show_statistics(const ShowFrame& frame);

// What the observer also records per fragment, for the maps; each costs
// a look at every executed instruction.
struct ShowWatch {
  bool steps = false;
  bool undefined_behaviour = false;  // interp/dynamic_checks.h, and the first non-finite value
  bool definedness = false;          // interp/defined_values.h: whether the value was assigned on its path
};

using ProbeMaker = std::function<ShowProbe(const CompiledMaterial&)>;

// Draws the scene frame after frame with every material's fragment shader
// probed, compiled once, into one renderer, as glint bench times it.
class ShowRenderer {
 public:
  // `what` names the probe in messages. Throws ShowExpressionError.
  ShowRenderer(const LoadedScene& loaded, RenderOptions options, const ProbeMaker& make_probe, ShowWatch watch,
               const std::string& what);
  ShowRenderer(const LoadedScene& loaded, const RenderOptions& options, const ShowRequest& request,
               ShowWatch watch = {});
  ~ShowRenderer();
  ShowRenderer(const ShowRenderer&) = delete;
  ShowRenderer& operator=(const ShowRenderer&) = delete;

  // Draws the frame again; valid until the next draw. Throws ShaderFailure.
  const ShowFrame& draw();

 private:
  struct Probes;
  const LoadedScene& loaded_;
  std::unique_ptr<Probes> probes_;
  ShowFrame frame_;
  std::unique_ptr<Renderer> renderer_;
};

// Draws the scene once with the probe. Throws ShowExpressionError for a bad
// expression or line, ShaderFailure when a shader stops (step budget).
ShowFrame draw_show_frame(const LoadedScene& loaded, const SceneOptions& scene, const ShowRequest& request,
                          ShowWatch watch = {});
// Draws the scene's own shaders once, watched: every fragment that ran is a
// Value with no value (--map cost, ub, overdraw).
ShowFrame draw_watched_frame(const LoadedScene& loaded, const SceneOptions& scene, ShowWatch watch);
// Draws with the `if` on the student's line `line` recording which way it
// went (tools/show/show_probe.h make_branch_probe): value x is 1 where the
// condition was ever true, y where it was ever false.
ShowFrame draw_branch_frame(const LoadedScene& loaded, const SceneOptions& scene, uint32_t line);

}  // namespace glint
