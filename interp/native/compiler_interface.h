// What the executor and the machine-code compiler (interp/native/compiler.cpp,
// built as the module libglint_native.so) pass each other. The module links
// LLVM, whose shared library takes about 50 ms to load, so glint opens it with
// dlopen only when a program has run long enough to pay for it
// (interp/native_code.h); these plain types are all that crosses.
#pragma once

#include <cstddef>
#include <cstdint>

#include "interp/program.h"

namespace glint::native {

// Instructions [first_pc, end_pc) of a code: ops that
// compiled_region_supports() accepts, with every if they open closed.
struct RegionSpan {
  uint32_t first_pc = 0;
  uint32_t end_pc = 0;
  // Registers the region writes that no one reads after it: their values
  // stay in vector registers and are never stored.
  const uint32_t* unstored = nullptr;
  uint32_t unstored_count = 0;
};

// Runs one region over a batch's 64 lanes of the 32-bit register file
// (register r's lanes at registers + r * 64), as the executor would op by
// op, for the lanes set in active_lanes: where all_active is 0, only those
// are stored. Returns the steps the executor would have counted, in which
// an if's branch counts only when some active lane took it.
using RegionFunction = uint64_t (*)(uint32_t* registers, uint64_t active_lanes, int32_t all_active);

// Compiles each span of `code` to a RegionFunction, in `functions`;
// steps[pc] is what code[pc] counts. Returns 0, or 1 with a one-line
// reason in `message`. Thread-safe.
using CompileRegions = int (*)(const Instruction* code, const uint32_t* steps, const RegionSpan* spans,
                               size_t span_count, RegionFunction* functions, char* message, size_t message_size);
// A line for glint --version: the compiler and the CPU it targets.
using DescribeCompiler = const char* (*)();

// What both sides were built with: the op table and the layout of these
// types. The loader opens a module only if its fingerprint is the
// executor's, so a module left from other sources is never run.
constexpr uint64_t interface_fingerprint() {
  uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](uint64_t value) { hash = (hash ^ value) * 1099511628211ull; };
  for (const op_table::OpFacts& facts : op_table::kOpFacts) {
    for (const char* c = facts.mnemonic; *c != 0; ++c) mix(static_cast<uint64_t>(*c));
    mix(static_cast<uint64_t>(facts.source_count));
    mix(static_cast<uint64_t>(facts.writes));
  }
  mix(sizeof(Instruction));
  mix(sizeof(RegionSpan));
  mix(5);  // the version of these functions' signatures
  return hash;
}
using InterfaceFingerprint = uint64_t (*)();

inline constexpr const char* kInterfaceFingerprintSymbol = "glint_native_interface_fingerprint";
inline constexpr const char* kCompileRegionsSymbol = "glint_native_compile_regions";
inline constexpr const char* kDescribeCompilerSymbol = "glint_native_describe";
inline constexpr const char* kModuleFileName = "libglint_native.so";

// The ops a region may hold: data ops whose every lane reads only its own
// lane of its sources, computed by a formula compiler.cpp spells as
// interp/float_kernels.h does, and ifs. Ops that call libm or the pow and
// exp kernels (interp/exponential_lanes.h), read other lanes (derivatives)
// or other registers by index, sample textures, or divide integers stay
// with the executor, as do the other control ops. An if (with its else)
// runs predicated: each branch on every lane, its results kept where the
// lane took it, as the executor's lane masks keep them; a region holds
// whole ifs only. An inlined call is whole too, and its return only the
// one just before its endcall, outside every if of the call, which hands
// every lane straight back (find_regions checks where returns stand).
// Statements and nops are skipped over.
constexpr bool compiled_region_supports(Op op) {
  switch (op) {
    case Op::Nop: case Op::Statement: case Op::IfBegin: case Op::Else: case Op::EndIf:
    case Op::CallBegin: case Op::Return: case Op::CallEnd:
    case Op::Move: case Op::Select:
    case Op::FloatNegate: case Op::FloatAdd: case Op::FloatSubtract: case Op::FloatMultiply: case Op::FloatDivide:
    case Op::Radians: case Op::Degrees: case Op::Sqrt: case Op::InverseSqrt: case Op::Abs: case Op::Sign:
    case Op::Floor: case Op::Ceil: case Op::Fract: case Op::Mod: case Op::Min: case Op::Max: case Op::Clamp:
    case Op::Mix: case Op::Step: case Op::Smoothstep:
    case Op::FloatLess: case Op::FloatLessEqual: case Op::FloatGreater: case Op::FloatGreaterEqual:
    case Op::FloatEqual: case Op::FloatNotEqual:
    case Op::IntNegate: case Op::IntAdd: case Op::IntSubtract: case Op::IntMultiply:
    case Op::IntLess: case Op::IntLessEqual: case Op::IntGreater: case Op::IntGreaterEqual:
    case Op::IntEqual: case Op::IntNotEqual:
    case Op::BoolAnd: case Op::BoolOr: case Op::BoolXor: case Op::BoolNot:
    case Op::IntToFloat: case Op::FloatToInt: case Op::BoolToFloat: case Op::FloatToBool: case Op::IntToBool:
    case Op::Dot: case Op::Normalize: case Op::MultiplyAdd: case Op::MultiplySubtract: case Op::SubtractProduct:
      return true;
    default:
      return false;
  }
}

}  // namespace glint::native
