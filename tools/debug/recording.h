// The debugger's recordings: one shader invocation run once under trace
// recorders, so that every later command (forwards or in reverse) only
// navigates the recording. A fragment keeps all four lanes of its 2×2 quad,
// because derivatives and `quad EXPR` need the neighbours. A recording can
// be made again with values `set var` gave the debugged lane, so that what
// follows is computed from them.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tools/invocation/invocation.h"
#include "tools/invocation/unread_inputs.h"
#include "tools/scene/scene_input.h"
#include "interp/dynamic_checks.h"
#include "interp/trace.h"

namespace glint {

constexpr int kQuadLanes = 4;

// The most instructions a recorded run may dispatch. A recording keeps
// every write, so a shader that runs out of a large --step-budget is
// recorded up to here only, which is enough to walk its first iterations.
constexpr uint64_t kRecordingLimit = 250'000;

// Where one lane's trace stood at some moment: `steps` steps begun, the last
// of them with `writes` writes made.
struct TraceCursor {
  uint32_t steps = 0;
  uint32_t writes = 0;
};

// A value `set var` gave one register of the debugged lane, as step
// `position` begins (position == the recording's steps: after the last).
struct RegisterEdit {
  size_t position = 0;
  uint32_t reg = 0;
  Scalar value{};
  Scalar before{};  // what the register held then, filled in by the replay
};

// Why a recorded run ended before the shader did: the step budget.
struct BudgetStop {
  bool stopped = false;
  uint64_t budget = 0;       // the instructions the recorded run could dispatch
  uint64_t draw_budget = 0;  // the draw's --step-budget (larger when kRecordingLimit cut it)
  SourceLocation where;      // the innermost loop it stopped in, or its statement
  TraceStep step;            // the statement it stopped in; its writes are not applied
};

// A check glint check makes (interp/dynamic_checks.h) that a step of the
// debugged lane failed: undefined behaviour, as the statement ran.
struct StepCheck {
  size_t position = 0;  // the step
  CheckKind kind = CheckKind::NanOrInf;
  std::string message;  // what happened, as glint check says it
};

struct Recording {
  Stage stage = Stage::Fragment;
  const LoadedScene* loaded = nullptr;
  const Program* program = nullptr;
  std::vector<const ShaderSource*> sources;  // the material's two shaders, for listing lines
  MaterialOptions material;                  // the prelude the shaders were compiled with
  ExecutionOptions execution;                // what the draw ran it with (textures, derivatives)
  size_t mesh = 0;
  std::string mesh_name;
  std::string description;                   // e.g. "fragment at pixel (250, 120)"
  ImagePixel pixel;                          // fragment: the pixel asked for
  int layer = -1;                            // fragment: its place in the pixel's history

  // The debugged invocation: lane `lane` of the batch it ran in.
  int lane = 0;
  Trace trace;
  BudgetStop stop;
  std::vector<RegisterEdit> edits;  // in position order
  std::vector<StepCheck> checks;    // in position order

  // Fragment only: each other lane of the quad (the debugged lane's is
  // `trace`), and for each step of `trace` (and its end, one more entry)
  // where every lane's trace stood when it began.
  std::array<Trace, kQuadLanes> quad;
  std::vector<std::array<TraceCursor, kQuadLanes>> quad_cursors;
  int quad_x = 0, quad_y = 0;  // GL window coordinates of the quad's lane 0
  uint8_t coverage = 0;        // lanes inside the triangle; the others are helpers
  PrimitiveKind primitive = PrimitiveKind::Triangles;
  uint32_t triangle = 0;                 // the primitive's number in its draw
  std::vector<uint32_t> corner_vertices;  // the primitive's vertices (3, 2 or 1), for `vertex K`
  int image_height = 0;
  // The draw itself stopped at the step budget in a fragment shader, so the
  // pixel's fragments are the rasterizer's (probe_pixel_unshaded).
  bool draw_stopped = false;
  std::string draw_error;  // the draw's message then
  std::vector<std::string> draw_warnings;  // what the probed draw said (a uniform nobody sets)
  std::shared_ptr<const ProbedFragment> fragment;  // the start state replays load

  // Vertex only.
  uint32_t vertex = 0;
  std::shared_ptr<const VertexInvocation> vertex_invocation;

  // What the shader may read but does not hold (built-ins, uniforms,
  // varyings or attributes it does not read), for the debugger's scope.
  std::vector<UnreadInput> unread;
};

// Records the fragment `pixel` shows, or its `layer`-th fragment in draw
// order when layer >= 0. Throws UsageError when no fragment covers it.
Recording record_fragment(const LoadedScene& loaded, const SceneOptions& scene, ImagePixel pixel, int layer);

// Records vertex `vertex` of mesh `mesh_index`, run in its batch as in the draw.
Recording record_vertex(const LoadedScene& loaded, const SceneOptions& scene, size_t mesh_index, uint32_t vertex);

// Records the same invocation again from its start, with `edits` given to
// the debugged lane. The run is the same as before up to the first edit, so
// the new recording agrees with the old one up to that position. False, with
// the recording untouched, when a position was not reached.
bool replay_with_edits(Recording& recording, std::vector<RegisterEdit> edits);

// Where lane `lane` of a fragment's quad sits in the image.
ImagePixel quad_lane_pixel(const Recording& recording, int lane);
// Whether lane `lane` is inside the triangle; the others are helper lanes.
bool quad_lane_covered(const Recording& recording, int lane);
// The statement lane `lane`'s own trace stands in as step `position` of the
// debugged lane begins; null before its first.
const TraceStep* quad_lane_step(const Recording& recording, int lane, size_t position);

// Lane `lane`'s registers at `cursor` of its trace.
std::vector<Scalar> registers_at(const Trace& trace, const TraceCursor& cursor);

}  // namespace glint
