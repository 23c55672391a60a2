// Fusing the lowering's dot products, normalizations and summed products
// into Dot, Normalize and the multiply-add ops (interp/dot_fusion.h).
#include "interp/dot_fusion.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "interp/op_writes.h"

namespace glint {

namespace {

bool is_op(const std::vector<Instruction>& code, size_t pc, Op op) { return pc < code.size() && code[pc].op == op; }

// A run of `length` instructions at some pc that one fused instruction does.
struct Fusion {
  size_t length = 0;  // 0: no run starts there
  Instruction fused;
};

// Whether a fused op may skip storing `reg`: the run writes it once and is
// all that reads it, `reads` times. A register the run also reads as a
// component would be read more often, so this also keeps a fused op from
// reading a component the run would have overwritten.
bool lives_inside(const std::vector<RegisterUse>& uses, uint32_t reg, uint32_t reads) {
  return reg < uses.size() && uses[reg].reads == reads && uses[reg].writes == 1 && !uses[reg].ranged &&
         !uses[reg].output;
}

// The fused instruction takes the place, the precision and the location of
// the run's last one.
Fusion fused_run(const std::vector<Instruction>& code, size_t pc, size_t length, Op op, uint32_t dst, uint32_t a,
                 uint32_t b, uint32_t components) {
  Fusion fusion{length, code[pc + length - 1]};
  fusion.fused.op = op;
  fusion.fused.dst = dst;
  fusion.fused.a = a;
  fusion.fused.b = b;
  fusion.fused.c = fusion.fused.d = kNoRegister;
  fusion.fused.imm = static_cast<int32_t>(components);
  return fusion;
}

Fusion match_dot(const std::vector<Instruction>& code, size_t pc, const std::vector<RegisterUse>& uses) {
  if (!is_op(code, pc, Op::FloatMultiply) || !is_op(code, pc + 1, Op::FloatMultiply) ||
      !is_op(code, pc + 2, Op::FloatAdd)) {
    return {};
  }
  const uint32_t a = code[pc].a, b = code[pc].b;
  auto product_of = [&](size_t at, uint32_t component) {
    return code[at].a == a + component && code[at].b == b + component;
  };
  if (!product_of(pc + 1, 1)) return {};
  const uint32_t first = code[pc].dst, second = code[pc + 1].dst;
  const Instruction& sum = code[pc + 2];
  if (sum.a != first || sum.b != second || !lives_inside(uses, first, 1) || !lives_inside(uses, second, 1)) {
    return {};
  }
  // Only the sum a run ends with may be read after it; the rest live inside it.
  uint32_t components = 2, total = sum.dst;
  size_t length = 3;
  while (components < 4) {
    const size_t next = pc + length;
    if (!is_op(code, next, Op::FloatMultiply) || !is_op(code, next + 1, Op::FloatAdd)) break;
    if (!product_of(next, components)) break;
    const uint32_t product = code[next].dst;
    const Instruction& added = code[next + 1];
    if (added.a != total || added.b != product || !lives_inside(uses, total, 1) ||
        !lives_inside(uses, product, 1)) {
      break;
    }
    total = added.dst;
    ++components;
    length += 2;
  }
  return fused_run(code, pc, length, Op::Dot, total, a, b, components);
}

// normalize(v) after the dots are fused: `dot d, v, v; inversesqrt r, d;`
// then `fmul x+k, v+k, r` for each component, into consecutive registers
// that are v's own or apart from them (else a product would overwrite a
// component a later one reads).
Fusion match_normalize(const std::vector<Instruction>& code, size_t pc, const std::vector<RegisterUse>& uses) {
  if (!is_op(code, pc, Op::Dot) || !is_op(code, pc + 1, Op::InverseSqrt) || !is_op(code, pc + 2, Op::FloatMultiply)) {
    return {};
  }
  const Instruction& dot = code[pc];
  const uint32_t v = dot.a, components = static_cast<uint32_t>(dot.imm);
  const uint32_t scale = code[pc + 1].dst;
  if (dot.b != v || code[pc + 1].a != dot.dst || !lives_inside(uses, dot.dst, 1) ||
      !lives_inside(uses, scale, components)) {
    return {};
  }
  const uint32_t x = code[pc + 2].dst;
  for (uint32_t k = 0; k < components; ++k) {
    const size_t at = pc + 2 + k;
    if (!is_op(code, at, Op::FloatMultiply)) return {};
    if (code[at].dst != x + k || code[at].a != v + k || code[at].b != scale) return {};
  }
  const bool apart = x + components <= v || v + components <= x;
  if (x != v && !apart) return {};
  return fused_run(code, pc, 2 + components, Op::Normalize, x, v, kNoRegister, components);
}

// Replaces every run `match` finds by its fused instruction, in the place
// of the run's last one: so it counts the run's steps and takes that one's
// original pc.
template <class Match>
void replace_runs(const Program& program, ElidedCode& code, const Match& match) {
  const std::vector<RegisterUse> uses = register_uses(program, code.code);
  std::vector<Instruction> rewritten = code.code;
  std::vector<bool> dropped(rewritten.size(), false);
  for (size_t pc = 0; pc < code.code.size();) {
    const Fusion fusion = match(code.code, pc, uses);
    if (fusion.length == 0) {
      ++pc;
      continue;
    }
    for (size_t k = pc; k + 1 < pc + fusion.length; ++k) dropped[k] = true;
    rewritten[pc + fusion.length - 1] = fusion.fused;
    pc += fusion.length;
  }
  code = keep_undropped(code, rewritten, dropped);
}

// The fused op that computes `sum` with its operand `product` (written by
// `fmul product, a, b`) computed in place, if there is one.
std::optional<Op> fused_sum(const Instruction& sum, uint32_t product) {
  const bool first = sum.a == product, second = sum.b == product;
  if (first == second) return std::nullopt;  // neither, or the product twice
  if (sum.op == Op::FloatAdd) return Op::MultiplyAdd;
  if (sum.op == Op::FloatSubtract) return first ? Op::MultiplySubtract : Op::SubtractProduct;
  return std::nullopt;
}

// How far after a product its sum is looked for. The lowering puts a sum
// within a few instructions of its product (a vector's components side by
// side); the bound keeps the pass linear in a long straight shader.
constexpr size_t kSumReach = 32;

}  // namespace

void fuse_products_into_sums(const Program& program, ElidedCode& code) {
  const std::vector<RegisterUse> uses = register_uses(program, code.code);
  std::vector<Instruction> rewritten = code.code;
  std::vector<bool> dropped(rewritten.size(), false);
  for (size_t pc = 0; pc < rewritten.size(); ++pc) {
    const Instruction product = rewritten[pc];
    if (product.op != Op::FloatMultiply || !lives_inside(uses, product.dst, 1)) continue;
    for (size_t at = pc + 1; at < std::min(rewritten.size(), pc + 1 + kSumReach); ++at) {
      Instruction& reader = rewritten[at];
      if (op_group(reader.op) == OpGroup::Control) break;
      if (names_as_source(reader, product.dst)) {
        const std::optional<Op> op = fused_sum(reader, product.dst);
        if (!op) break;
        const uint32_t other = reader.a == product.dst ? reader.b : reader.a;
        reader.op = *op;
        reader.a = product.a;
        reader.b = product.b;
        reader.c = other;
        dropped[pc] = true;
        break;
      }
      if (may_write(reader, product.a) || may_write(reader, product.b)) break;
    }
  }
  code = keep_undropped(code, rewritten, dropped);
}

void fuse_dot_products(const Program& program, ElidedCode& code) {
  replace_runs(program, code, match_dot);
  replace_runs(program, code, match_normalize);
}

}  // namespace glint
