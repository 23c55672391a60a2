// Dynamic checks (glint check): an ExecutionObserver that watches every op
// of a run for undefined behaviour (GLSL ES 1.00 §8 domains, §5.9 division,
// §4.1.9 indexing), NaN and Inf production, finite blow-ups near a
// singularity (interp/near_singular.h), reads of locals never written,
// and, in shadow mode, runs every float op again in fp64 (with the Fp64
// model's own definitions, interp/float_ops.h) to find where the fp32 result
// departs from it and which op amplified the departure.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "interp/executor.h"
#include "interp/near_singular.h"
#include "interp/program.h"

namespace glint {

enum class CheckKind : uint8_t {
  NanOrInf,
  PowDomain,
  LogDomain,
  SqrtDomain,
  InverseSqrtDomain,
  AsinAcosDomain,
  AtanZero,
  DivideByZero,
  ModZero,
  NormalizeZero,
  ClampBounds,
  SmoothstepEdges,
  IndexOutOfRange,
  ReadBeforeWrite,
  StepBudget,
  PrecisionLoss,
  NearSingular,       // interp/near_singular.h: a finite blow-up
  DivisorSignChange,
  // Shadow mode, per statement, for the precision report: how much the
  // line amplifies its inputs' relative error, and where fp32 first departs
  // from fp64 by more than the ulps threshold.
  Amplification,
  UlpDeparture,
};

// The finding kind's name as printed and in JSON, e.g. "pow-domain".
const char* check_kind_name(CheckKind kind);

struct DynamicFinding {
  CheckKind kind = CheckKind::NanOrInf;
  Stage stage = Stage::Vertex;
  uint32_t pc = 0;          // first instruction that hit it
  SourceLocation where;     // the student's line (out of the prelude, up the inline chain)
  uint64_t count = 0;       // invocations that hit it
  std::string example;      // e.g. "pixel (120, 87): pow(-0.25, 50)"
  uint64_t example_tag = 0; // the describer's tag of the example's lane
  std::string message;      // what happened, one sentence
  double condition = 0.0;   // PrecisionLoss: estimated condition number of the op
  double departure = 0.0;   // PrecisionLoss: largest fp32-vs-fp64 departure seen (8-bit levels, or relative);
                            // UlpDeparture: the largest, in ulps
};

// Names lane `lane` of the coming batch for an example ("pixel (x, y)",
// "vertex 12") and tags it with a number the caller can map back to the
// invocation; the checker hands both back in the finding and reads neither.
struct LaneName {
  std::string text;
  uint64_t tag = 0;
};
using LaneDescriber = std::function<LaneName(int lane)>;

struct DynamicCheckOptions {
  // Also run every float op in fp64 beside the real one (slower; for --stress).
  bool shadow_fp64 = false;
  // Departure to report: 8-bit levels of the colour for a fragment Program,
  // relative error times 255 for a vertex Program's outputs.
  double level_threshold = 2.0;
  // Registers compared at the end of a batch in shadow mode: the colour (4
  // floats) of a fragment Program, gl_Position and varyings of a vertex one.
  std::vector<uint32_t> output_registers;
  // In shadow mode: the ulps by which an fp32 result may depart from fp64
  // (rounded to fp32) before its line is named the first to depart.
  uint32_t ulps_threshold = 16;
  // In shadow mode: also measure each statement (Amplification,
  // UlpDeparture), for the precision report; it costs a look at every lane of every float op.
  bool measure_statements = false;
};

class DynamicChecker : public ExecutionObserver {
 public:
  DynamicChecker(const Program& program, const DynamicCheckOptions& options);

  // Before each run: the executor that runs it, the lanes that are real
  // invocations (helpers are left out of counts), and how to name a lane.
  void begin_batch(const Executor& executor, LaneMask real_lanes, LaneDescriber describe);
  // After each run: counts the batch's invocations and, in shadow mode,
  // compares the outputs with their fp64 shadows. `finished` are the lanes
  // whose outputs are used (not discarded).
  void end_batch(LaneMask finished);
  // A run that stopped early (step budget).
  void note_error(const ExecutionError& error);

  void before_instruction(uint32_t pc, LaneMask active) override;
  void after_instruction(uint32_t pc, LaneMask active) override;

  // Findings so far, ordered by line then kind.
  std::vector<DynamicFinding> findings() const;
  // Adds another checker's findings (of the same Program), e.g. another thread's.
  void merge(const DynamicChecker& other);

  uint64_t invocations() const { return invocations_; }

  // What lane `lane` of the current batch hit first, in execution order,
  // and where; kind NanOrInf with no location when it hit nothing. Valid
  // until end_batch, so that a map can colour each invocation by its cause.
  struct LaneHit {
    bool hit = false;
    CheckKind kind = CheckKind::NanOrInf;
    SourceLocation where;
  };
  const LaneHit& first_hit(int lane) const { return first_hits_[lane]; }

  // In shadow mode, the fp64 shadow of a register's lanes in the current
  // batch (each float op computed as the Fp64 model computes it); nullptr
  // otherwise.
  const double* shadow_lanes(uint32_t reg) const {
    return shadow_.empty() || reg >= program_.register_count() ? nullptr
                                                               : &shadow_[static_cast<size_t>(reg) * kBatchLanes];
  }

 private:
  struct Entry {
    DynamicFinding finding;
    LaneMask batch_lanes = 0;  // lanes of the current batch that hit it
  };
  // Per lane, the first op where the fp32 error grew well beyond its inputs'.
  struct Amplifier {
    uint32_t pc = kNoRegister;
    double condition = 0.0;
    double digits = 0.0;
    std::string operands;
  };

  void report(CheckKind kind, uint32_t pc, LaneMask lanes, const std::string& operands,
              const std::string& message);
  void check_float_domain(uint32_t pc, const Instruction& instruction, LaneMask lanes);
  void check_index(uint32_t pc, const Instruction& instruction, LaneMask lanes);
  void check_reads(uint32_t pc, const Instruction& instruction, LaneMask lanes);
  void shadow_after(uint32_t pc, const Instruction& instruction, LaneMask lanes);
  // Per statement, in shadow mode: the op's relative condition number and
  // whether this lane's fp32 result first departs from fp64 here.
  void measure_statement(uint32_t pc, const Instruction& instruction, int lane, double a, double b, double c,
                         double reference, float computed);
  int32_t index_value(uint32_t reg, int lane) const;
  LaneName lane_name(int lane) const;
  // The register an indexed load reads in `lane`.
  uint32_t loaded_register(const Instruction& instruction, int lane) const;
  std::string operand_text(const Instruction& instruction, int lane) const;
  SourceLocation student_location(uint32_t pc) const;
  bool at_call_of(uint32_t pc, const char* function) const;

  const Program& program_;
  DynamicCheckOptions options_;
  const Executor* executor_ = nullptr;
  LaneMask real_lanes_ = 0;
  LaneDescriber describe_;
  uint64_t invocations_ = 0;

  std::map<std::pair<uint32_t, CheckKind>, Entry> entries_;  // by (location index, kind)

  // Read-before-write: the locals' registers and the lanes that wrote them this batch.
  std::vector<uint8_t> local_register_;
  std::vector<LaneMask> written_;

  // NaN production: the lanes whose float sources were all finite before the op.
  LaneMask finite_sources_ = 0;
  float source_values_[4][kBatchLanes] = {};

  NearSingularWatch near_singular_;

  LaneHit first_hits_[kBatchLanes] = {};
  LaneMask hit_lanes_ = 0;

  // Shadow mode.
  std::vector<double> shadow_;  // register_count * kBatchLanes
  std::vector<Amplifier> amplifiers_;
  // Per pc, in shadow mode: the largest condition number seen and where,
  // and the invocations whose first departure beyond the ulps threshold it was.
  struct Statement {
    double condition = 0.0;
    std::string condition_example;
    uint64_t condition_tag = 0;
    uint64_t departures = 0;
    double worst_ulps = 0.0;
    std::string departure_example;
    uint64_t departure_tag = 0;
  };
  std::vector<Statement> statements_;
  LaneMask departed_ = 0;
  uint32_t last_output_pc_ = 0;
};

}  // namespace glint
