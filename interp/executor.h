// The batch executor: runs one Program over up to kBatchLanes invocations at
// once, structure-of-arrays, with lane masks for divergent control flow.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "interp/native_code.h"
#include "interp/program.h"

namespace glint {

constexpr int kBatchLanes = 64;
using LaneMask = uint64_t;  // bit i = lane i

// Lanes 0 .. count-1: a batch of `count` invocations.
inline LaneMask first_lanes(int count) {
  return count >= kBatchLanes ? ~LaneMask{0} : (LaneMask{1} << count) - 1;
}

// One register's lanes hold these 32 bits each.
union Scalar {
  float f;
  int32_t i;
  uint32_t u;
};

// One lane of the Fp64 register file: a float register holds a double, an
// int or bool register its int32 value sign-extended.
union WideScalar {
  double f;
  int64_t i;
  uint64_t u;
};

enum class DerivativeMode : uint8_t {
  Fine,    // each row / column of the quad takes its own difference
  Coarse,  // the whole quad uses the difference of its top row / left column
};

// Bound textures, defined in interp/texture.h; a sampler register holds an
// index into the list (its texture unit).
struct TextureUnit;
using TextureUnits = std::vector<std::shared_ptr<const TextureUnit>>;

// How float arithmetic is carried out. Fp32 is what llvmpipe does for
// highp: IEEE float32 with llvmpipe's rules for NaN, infinities, signed
// zeros and denormals (flushed to zero), op by op (interp/float_kernels.h).
// Fp64 is the reference the others are measured against: every float op is
// computed in double (texture filtering stays float), inputs written through
// lanes() are widened when run() starts and every register is narrowed back
// to float when it ends. MediumpAsFp16 computes in float but rounds every
// result of a mediump or lowp op (Instruction::precision), and every mediump
// or lowp uniform, attribute and varying at the start of a run, to IEEE
// binary16 (ties to even, overflow to infinity, subnormals kept), as mobile
// GPUs do; highp stays float.
enum class FloatModel : uint8_t { Fp32, Fp64, MediumpAsFp16 };

struct ExecutionOptions {
  // Instructions one batch may dispatch before execution stops with an error.
  uint64_t step_budget = 50'000'000;
  DerivativeMode derivatives = DerivativeMode::Fine;
  // Texture units the program's samplers read; a missing unit samples as (0, 0, 0, 1).
  TextureUnits textures;
  FloatModel float_model = FloatModel::Fp32;
  // When a float run for outputs compiles the code's regions (data ops,
  // ifs, simple calls) to machine code (interp/native_code.h). A one-off command would not
  // win back the compiler's load; a benchmark's frames or a viewer's do.
  native::CompilePolicy machine_code = native::CompilePolicy::AfterWarmUp;
};

// Why a run stopped early; empty `message` when it ran to the end.
struct ExecutionError {
  std::string message;     // e.g. "step budget of 50000000 exceeded in a loop"
  SourceLocation where;    // the loop (or op) it stopped in
  std::string file;        // program.files[where.file], so the message can name it
  Stage stage = Stage::Vertex;
  bool failed() const { return !message.empty(); }
};

// Called for each executed instruction when tracing; lane values can be read
// through the executor. Kept as an interface so the hot path pays one branch.
// In an Fp64 run lanes() still holds what the observer expects: the executor
// narrows each instruction's destination to float right after it runs (before
// after_instruction), and Executor::wide_lanes() gives the double values.
class ExecutionObserver {
 public:
  virtual ~ExecutionObserver() = default;
  // Called before `program.code[pc]` runs, so its operands can still be read
  // when the instruction overwrites one of them.
  virtual void before_instruction(uint32_t pc, LaneMask active) {}
  // Called after `program.code[pc]` ran with `active` lanes enabled.
  virtual void after_instruction(uint32_t pc, LaneMask active) = 0;
  // False for an observer that reads only the registers a run ends with:
  // the run then takes the unobserved path, with no call per instruction.
  virtual bool watches_instructions() const { return true; }
};

// Thrown by the Executor's constructor when a Program is malformed (a register
// out of range, unbalanced control structure); `what()` is one line naming the pc.
class ProgramError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Executor {
 public:
  // Checks the program (throws ProgramError) and loads its constants into
  // every lane. The Program must outlive the Executor.
  explicit Executor(const Program& program);

  // Which copy of the run loop this CPU runs: "avx2" (AVX2, FMA and BMI2)
  // or "baseline" (SSE2, or forced with GLINT_KERNELS=baseline). Both give
  // the same bits.
  static const char* kernel_set();

  const Program& program() const { return program_; }

  // The kBatchLanes values of a register. Inputs (attributes, varyings,
  // gl_FragCoord, …) are written here before run(); outputs read after.
  Scalar* lanes(uint32_t reg) { return &registers_[static_cast<size_t>(reg) * kBatchLanes]; }
  const Scalar* lanes(uint32_t reg) const { return &registers_[static_cast<size_t>(reg) * kBatchLanes]; }

  // During an Fp64 run (that is, from an observer's callbacks) the double
  // values of a register; nullptr when no Fp64 run has happened. After the
  // run they keep the last run's wide results.
  const WideScalar* wide_lanes(uint32_t reg) const {
    return wide_registers_.empty() ? nullptr : &wide_registers_[static_cast<size_t>(reg) * kBatchLanes];
  }

  // Writes the same value to every lane, e.g. a uniform. Stays across runs.
  void broadcast(uint32_t reg, Scalar value);

  // Runs the program on the lanes in `lanes_present`, in the FPU modes of
  // its float model (interp/float_environment.h). For fragments, lanes
  // 4k..4k+3 are one 2×2 quad ordered (x,y) (x+1,y) (x,y+1) (x+1,y+1);
  // helper lanes are present (they compute derivatives) and the caller
  // ignores their outputs. Lanes outside `lanes_present` may be overwritten
  // with unspecified values (uniform code runs unmasked over the whole batch).
  ExecutionError run(LaneMask lanes_present, const ExecutionOptions& options,
                     ExecutionObserver* observer = nullptr);
  // run() for a caller that reads only the program's outputs (gl_Position,
  // gl_PointSize, a vertex shader's varyings, gl_FragColor, gl_FragData)
  // and discarded() afterwards: copies into locals may be elided
  // (interp/copy_elision.h) and dot products fused (interp/dot_fusion.h),
  // so the register of a local or of a dot's products is left unspecified. The
  // outputs, the step count and a step-budget error are run()'s. With an
  // observer, which may read any register, it is run().
  ExecutionError run_for_outputs(LaneMask lanes_present, const ExecutionOptions& options,
                                 ExecutionObserver* observer = nullptr);

  // Lanes that executed `discard` in the last run.
  LaneMask discarded() const { return discarded_; }
  // Instructions dispatched by the last run.
  uint64_t steps() const { return steps_; }
  // Regions of the elided code a float run for outputs runs as machine code
  // (interp/native_code.h); 0 until it has compiled or found them.
  size_t compiled_regions() const { return compiled_ != nullptr ? compiled_->region_count() : 0; }

 private:
  static constexpr uint32_t kNoPc = 0xffffffffu;

  // Where a control op's structure continues, found once at construction so
  // the run never searches: IfBegin -> its Else or EndIf, Else -> EndIf,
  // LoopBegin -> LoopEnd (and its LoopContinue), CallBegin -> CallEnd.
  struct ControlLink {
    uint32_t jump = kNoPc;
    uint32_t continue_point = kNoPc;
  };

  // One open if, loop or inlined call. Lanes a frame took out of `active_`
  // (then-branch lanes, lanes that broke, continued or returned) are held in
  // its masks until its end puts them back.
  struct Frame {
    enum class Kind : uint8_t { If, Loop, Call };
    Kind kind = Kind::If;
    bool in_else = false;
    uint32_t begin_pc = 0;
    LaneMask entry = 0;      // lanes active when the frame opened
    LaneMask held = 0;       // If: lanes that took the then-branch; Loop: broke; Call: returned
    LaneMask continued = 0;  // Loop only: lanes waiting at LoopContinue
  };

  // One code the run loop can execute: the program's own, or its elided copy.
  struct Code {
    const Instruction* instructions = nullptr;
    uint32_t size = 0;
    std::vector<ControlLink> links;
    std::vector<uint32_t> steps;        // the original instructions each stands for
    std::vector<uint32_t> original_pc;  // the program's pc of each
  };

  // Checks `code` and links its control structure into `links`; sizes frames_.
  void check_code(const Instruction* code, uint32_t size, std::vector<ControlLink>& links);
  void find_compiled_code(LaneMask lanes_present, const ExecutionOptions& options);
  ExecutionError start_run(LaneMask lanes_present, const ExecutionOptions& options, ExecutionObserver* observer,
                           bool elided);
  const Code& running_code() const { return running_elided_ ? elided_ : whole_; }
  template <bool kObserve, FloatModel kModel>
  ExecutionError run_code(const ExecutionOptions& options, ExecutionObserver* observer);
  // The same loop with every kernel it calls compiled into it for AVX2 and
  // BMI2, run when the CPU has them (interp/executor_run.cpp says when).
  template <bool kObserve, FloatModel kModel>
  ExecutionError run_code_avx2(const ExecutionOptions& options, ExecutionObserver* observer);
  // run_code or run_code_avx2, whichever this CPU runs.
  template <bool kObserve, FloatModel kModel>
  ExecutionError run_code_on_this_cpu(const ExecutionOptions& options, ExecutionObserver* observer);
  void set_active(LaneMask active);
  template <class Storage>
  static LaneMask lanes_where_true(const Storage* values);
  // Fp64: copies the 32-bit register file into the wide one and back.
  void widen_registers();
  void narrow_registers();
  void narrow_register(uint32_t reg);
  void widen_register(uint32_t reg);
  void round_half_inputs();
  template <bool kWide>
  void texture(const Instruction& instruction, const ExecutionOptions& options);
  Frame* innermost(Frame::Kind kind, bool stop_at_call);
  uint32_t rejoin_pc(uint32_t pc) const;
  // `original_pc` is the program's pc of the instruction the budget ran out on.
  ExecutionError budget_error(uint32_t original_pc, uint64_t budget) const;
  SourceLocation location_of(uint32_t original_pc) const;

  const Program& program_;
  std::vector<Scalar> registers_;
  std::vector<WideScalar> wide_registers_;  // sized on the first Fp64 run
  LaneMask discarded_ = 0;
  uint64_t steps_ = 0;

  Code whole_;
  // Built on the first run_for_outputs; elided_ points into elided_instructions_.
  std::vector<Instruction> elided_instructions_;
  Code elided_;
  bool elided_built_ = false;
  bool running_elided_ = false;
  // The elided code's compiled regions (interp/native_code.h), run in place
  // of their ops by a float run for outputs; asked for until found or compiled.
  std::shared_ptr<const native::CompiledCode> compiled_;
  bool compile_asked_ = false;
  bool looked_for_compiled_ = false;  // in the cache, once, on the first run
  uint64_t lanes_before_compiling_ = native::kWarmUpLanes;
  const native::CompiledCode* running_compiled_ = nullptr;
  std::vector<Frame> frames_;  // sized to the deepest nesting, so run() never allocates
  size_t frame_count_ = 0;
  LaneMask present_ = 0;
  LaneMask active_ = 0;
  // Lanes out of action for now: held by some frame, returned from main, or discarded.
  LaneMask suspended_ = 0;
  bool all_active_ = true;  // active_ == present_: ops write without masking
  alignas(64) uint32_t active_bits_[kBatchLanes] = {};  // ~0u for active lanes, for blending
};

}  // namespace glint
