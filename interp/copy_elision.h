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

// `code` with `rewritten` instructions in place of its own and the `dropped`
// ones left out; a dropped instruction's steps count on the next kept one,
// which each pass leaves after it (elide_copies keeps the last instruction).
ElidedCode keep_undropped(const ElidedCode& code, const std::vector<Instruction>& rewritten,
                          const std::vector<bool>& dropped);

// After the fusions (interp/dot_fusion.h): `op s, ...` then `mov d, s` in
// the same stretch of code (no control op between, so both run on the same
// lanes) becomes `op d, ...`, where s is written and read only there, is no
// output and not reached through a range, d is of s's kind and not reached
// through a range, and nothing between reads or writes d. Each lane that
// ran the copy holds the same value in d; s, which only the copy read, is
// not written. The copy's steps count on the op that now writes d, which
// runs whenever the copy did, so a jump that skips both skips its steps.
// One function's last `return; endcall` may stand between, as when main
// copies what a call returned (gl_FragColor = vec4(shade(...), 1.0)), when
// that function returns nowhere else: then the lanes that reach the copy
// are those that ran the op (a discarded lane reaches neither). The copy's
// steps then count on the endcall, which runs once per call, just before
// the copy, on the call's line.
void retarget_copied_results(const Program& program, ElidedCode& code);

}  // namespace glint
