// The code a run executes when its caller reads only the program's outputs
// (the pipeline's vertex and fragment stages): a Program's code with its
// statement marks dropped and its copies between locals elided, each reader
// of a copy reading the copied register instead. The results are the same
// bits, and every instruction counts the original instructions it stands
// for, so the step count and the step budget are those of the whole code.
#pragma once

#include <cstdint>
#include <vector>

#include "interp/program.h"

namespace glint {

struct ElidedCode {
  std::vector<Instruction> code;
  // Per instruction: how many of the original's instructions it stands for
  // (itself and the dropped ones just before it), and the original's pc of it.
  std::vector<uint32_t> steps;
  std::vector<uint32_t> original_pc;
};

constexpr uint32_t kNever = 0xffffffffu;

// What some code of a Program does with one of its registers; the passes
// that build a run for outputs' code decide from these what they may drop.
struct RegisterUse {
  uint32_t reads = 0;  // instructions that name it as a source
  uint32_t writes = 0;
  uint32_t last_write = kNever;  // pcs in the code
  uint32_t first_read = kNever;
  // Part of an array an indexed op reaches, of a lookup's coordinates or of
  // a fused op's vectors: read or written through a range the counts miss,
  // so its name cannot be swapped nor its value dropped.
  bool ranged = false;
  // Read by the pipeline after the run: gl_Position, gl_PointSize,
  // gl_FragColor, gl_FragData or a vertex shader's varying.
  bool output = false;
};
std::vector<RegisterUse> register_uses(const Program& program, const std::vector<Instruction>& code);

// A copy `mov d, s` is elided only where all of a run's live lanes execute
// it (outside every if and loop, before any return or discard that could
// hold lanes back), when d is written nowhere else, read nowhere before,
// is no output and no array or texture operand, and s is written nowhere
// after. Then every lane that later reads d holds s's value there. A
// dropped instruction is kept when the next one is a jump's target, since
// a jump would skip it but not the instruction that counts it.
ElidedCode elide_copies(const Program& program);

}  // namespace glint
