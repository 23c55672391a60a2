// Dot products, normalizations and products summed in the code of a run
// for outputs: the
// lowering writes dot(a, b) of vec2, vec3 or vec4 as a product per
// component and a sum from left to right, each into its own register, and
// normalize(v) as dot(v, v), its inversesqrt and a product per component.
// When nothing else reads those registers, one Dot or Normalize op computes
// the same operations in the same order without storing them, so the
// outputs keep their bits and the batch passes over its register file once
// instead of five to eleven times. A product read only by a sum is summed
// where it is made.
#pragma once

#include "interp/copy_elision.h"
#include "interp/program.h"

namespace glint {

// Replaces each run of instructions
//   fmul m0, A, B;  fmul m1, A+1, B+1;  fadd s1, m0, m1;
//   [fmul m2, A+2, B+2;  fadd s2, s1, m2;  [fmul m3, A+3, B+3;  fadd s3, s2, m3]]
// by `dot s, A, B` over 2, 3 or 4 components, where every register the run
// writes but its last sum is written once, read once (by the run itself),
// is no output, is not reached through an array or a lookup's coordinates,
// and is none of the components. The Dot counts the steps of the run and
// takes the original pc of its last instruction, so the step count and a
// step-budget error stay those of the whole code. Then replaces each
//   dot d, V, V;  inversesqrt r, d;  fmul X+k, V+k, r  (for every component k)
// by `normalize X, V`, where d and r are read only there and X is V or
// apart from it. A NaN stays a NaN; which operand's NaN comes out, sign and
// payload, is the compiler's choice of operand order for an add or a
// multiply, here as in every other kernel.
void fuse_dot_products(const Program& program, ElidedCode& code);

// After fuse_dot_products: each `fmul t, a, b` whose one reader is a later
// `fadd d, t, c`, `fadd d, c, t`, `fsub d, t, c` or `fsub d, c, t` in the
// same stretch of code (no control op between, so both run on the same
// lanes) and at most 32 instructions on, with t written once, no output and not reached through a range,
// and a and b written nowhere between, is dropped, and the sum becomes
// `muladd d, a, b, c`, `mulsub d, a, b, c` or `subprod d, a, b, c`: the
// same product and sum, each rounded, without storing the product. The
// product's steps count on the instruction after it, as a dropped copy's do.
void fuse_products_into_sums(const Program& program, ElidedCode& code);

}  // namespace glint
