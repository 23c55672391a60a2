// Machine code for the regions of a run for outputs: runs of data ops with
// the whole ifs and simple inlined calls among them (compiler_interface.h
// says which), each compiled to one function that keeps its values in
// vector registers (interp/native/compiler.cpp), so that the executor
// dispatches once per region instead of once per op. Results have the
// executor's bits, a NaN's sign and payload aside: each op is compiled from
// the formula its kernel computes, and tests/native_code_test.cpp holds
// every shader case to it.
//
// The compiler is a module, libglint_native.so next to the glint program,
// opened only when first needed, because LLVM takes ~50 ms to load: a short
// command never pays it. Without the module, or with GLINT_MACHINE_CODE=off
// or GLINT_KERNELS=baseline, everything runs in the executor.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "interp/copy_elision.h"
#include "interp/native/compiler_interface.h"
#include "interp/program.h"

namespace glint::native {

struct CompiledRegion {
  uint32_t end_pc = 0;     // the first instruction after the region
  uint64_t steps = 0;      // the most the function can count (every branch taken), for the step budget
  RegionFunction function = nullptr;
};

// A code's compiled regions, by the pc each starts at.
class CompiledCode {
 public:
  CompiledCode(std::vector<int32_t> region_at_pc, std::vector<CompiledRegion> regions)
      : region_at_pc_(std::move(region_at_pc)), regions_(std::move(regions)) {}
  const CompiledRegion* region_at(uint32_t pc) const {
    const int32_t index = region_at_pc_[pc];
    return index < 0 ? nullptr : &regions_[static_cast<size_t>(index)];
  }
  size_t region_count() const { return regions_.size(); }

 private:
  std::vector<int32_t> region_at_pc_;
  std::vector<CompiledRegion> regions_;
};

// The regions a code would compile to: maximal runs of ops that
// compiled_region_supports(), each with enough data ops to be worth a call.
std::vector<RegionSpan> find_regions(const Instruction* code, uint32_t size);

// Of the registers `span` writes, those a run for outputs never reads after
// it: no output, not reached through a range, read only by the region's
// own ops after it wrote them (uses are register_uses() of the whole code).
std::vector<uint32_t> unstored_registers(const std::vector<RegisterUse>& uses, const Instruction* code,
                                         const RegionSpan& span);

// When an executor compiles a code: never, once it has run the code for
// kWarmUpLanes lanes, or on its first run. The caller asks for one
// (ExecutionOptions::machine_code); GLINT_MACHINE_CODE=off, auto or now
// overrides it, and GLINT_KERNELS=baseline means off.
enum class CompilePolicy : uint8_t { Off, AfterWarmUp, Now };
CompilePolicy compile_policy(CompilePolicy asked);
// About a 1000x1000 frame's fragments: fewer do not repay the module's load.
constexpr uint64_t kWarmUpLanes = uint64_t{1} << 20;

// The compiled regions of `code`, a run for outputs' code of `program`
// (steps[pc] = the program's instructions code[pc] stands for), compiling
// them if `compile`, else only if some executor already did. Every
// executor of the same code shares one copy: the cache holds each code
// whole, with the registers its regions leave unstored, and compares them
// whole, so a different program can never be handed another's functions.
// Null when the code has no region, or nothing could compile
// (native_code_status() says why).
std::shared_ptr<const CompiledCode> compiled_code_for(const Program& program, const Instruction* code, uint32_t size,
                                                      const uint32_t* steps, bool compile);

// A line for glint --version: the compiler, or why there is none, and
// what the environment asks.
std::string native_code_status();

}  // namespace glint::native
