// Fusing the lowering's dot products into Dot ops (interp/dot_fusion.h).
#include "interp/dot_fusion.h"

#include <cstdint>
#include <utility>
#include <vector>

#include "interp/op_writes.h"

namespace glint {

namespace {

// How often the code reads and writes one register, and whether it may be
// touched in ways the counts miss.
struct RegisterTouches {
  uint32_t reads = 0;
  uint32_t writes = 0;
  bool pinned = false;  // an output, or part of an array or a lookup's coordinates
};

std::vector<RegisterTouches> register_touches(const Program& program, const std::vector<Instruction>& code) {
  std::vector<RegisterTouches> touches(program.register_count());
  const std::vector<bool> outputs = output_registers(program);
  for (size_t reg = 0; reg < touches.size(); ++reg) touches[reg].pinned = outputs[reg];
  auto pin = [&](uint64_t first, uint64_t count) {
    for (uint64_t reg = first; reg < first + count && reg < touches.size(); ++reg) touches[reg].pinned = true;
  };
  for (const Instruction& instruction : code) {
    const uint32_t sources[] = {instruction.a, instruction.b, instruction.c, instruction.d};
    for (int k = 0; k < op_source_count(instruction.op); ++k) {
      if (sources[k] < touches.size()) ++touches[sources[k]].reads;
    }
    registers_written(instruction).for_each([&](uint32_t reg) {
      if (reg < touches.size()) ++touches[reg].writes;
    });
    const uint64_t elements = static_cast<uint64_t>(instruction.c) * static_cast<uint64_t>(instruction.imm);
    if (instruction.op == Op::LoadIndexed) pin(instruction.a, elements);
    if (instruction.op == Op::StoreIndexed) pin(instruction.dst, elements);
    if (op_group(instruction.op) == OpGroup::Texture) pin(instruction.b, 3);
    if (instruction.op == Op::Dot) {
      pin(instruction.a, static_cast<uint64_t>(instruction.imm));
      pin(instruction.b, static_cast<uint64_t>(instruction.imm));
    }
  }
  return touches;
}

bool is_op(const std::vector<Instruction>& code, size_t pc, Op op) { return pc < code.size() && code[pc].op == op; }

// The run of a dot product that starts at `pc`; components 0 when there is none.
struct DotRun {
  uint32_t components = 0;
  size_t length = 0;  // instructions
};

DotRun match_dot(const std::vector<Instruction>& code, size_t pc, const std::vector<RegisterTouches>& touches) {
  if (!is_op(code, pc, Op::FloatMultiply) || !is_op(code, pc + 1, Op::FloatMultiply) ||
      !is_op(code, pc + 2, Op::FloatAdd)) {
    return {};
  }
  const uint32_t a = code[pc].a, b = code[pc].b;
  // Only the sum a run ends with may be read after it; the rest live inside it.
  std::vector<uint32_t> inside;
  auto is_component = [&](uint32_t reg, uint32_t components) {
    return (reg >= a && reg - a < components) || (reg >= b && reg - b < components);
  };
  auto lives_inside = [&](uint32_t reg) {
    return reg < touches.size() && touches[reg].reads == 1 && touches[reg].writes == 1 && !touches[reg].pinned;
  };
  auto product_of = [&](size_t at, uint32_t component) {
    const Instruction& instruction = code[at];
    return instruction.a == a + component && instruction.b == b + component;
  };
  if (!product_of(pc + 1, 1)) return {};
  const uint32_t first = code[pc].dst, second = code[pc + 1].dst;
  const Instruction& sum = code[pc + 2];
  if (sum.a != first || sum.b != second || !lives_inside(first) || !lives_inside(second)) return {};
  inside = {first, second};

  DotRun run{2, 3};
  uint32_t total = sum.dst;
  while (run.components < 4) {
    const size_t next = pc + run.length;
    if (!is_op(code, next, Op::FloatMultiply) || !is_op(code, next + 1, Op::FloatAdd)) break;
    if (!product_of(next, run.components)) break;
    const uint32_t product = code[next].dst;
    const Instruction& added = code[next + 1];
    if (added.a != total || added.b != product || !lives_inside(total) || !lives_inside(product)) break;
    inside.push_back(total);
    inside.push_back(product);
    total = added.dst;
    ++run.components;
    run.length += 2;
  }
  // No register the run skips may be one it reads: the Dot reads them all first.
  for (uint32_t reg : inside) {
    if (is_component(reg, run.components)) return {};
  }
  return run;
}

}  // namespace

void fuse_dot_products(const Program& program, ElidedCode& code) {
  const std::vector<RegisterTouches> touches = register_touches(program, code.code);
  ElidedCode fused;
  fused.code.reserve(code.code.size());
  for (size_t pc = 0; pc < code.code.size();) {
    const DotRun run = match_dot(code.code, pc, touches);
    if (run.components == 0) {
      fused.code.push_back(code.code[pc]);
      fused.steps.push_back(code.steps[pc]);
      fused.original_pc.push_back(code.original_pc[pc]);
      ++pc;
      continue;
    }
    const size_t last = pc + run.length - 1;
    Instruction dot = code.code[last];
    dot.op = Op::Dot;
    dot.a = code.code[pc].a;
    dot.b = code.code[pc].b;
    dot.c = dot.d = kNoRegister;
    dot.imm = static_cast<int32_t>(run.components);
    uint32_t steps = 0;
    for (size_t k = pc; k <= last; ++k) steps += code.steps[k];
    fused.code.push_back(dot);
    fused.steps.push_back(steps);
    fused.original_pc.push_back(code.original_pc[last]);
    pc = last + 1;
  }
  code = std::move(fused);
}

}  // namespace glint
