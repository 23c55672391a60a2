// The machine-code compiler: turns a region of a program's code (its data
// ops, ifs run predicated, whole simple calls) into one function that walks the batch eight lanes at a time and
// keeps every value in vector registers, where the executor would load and
// store each op's 64 lanes. Built alone as libglint_native.so, the only part
// of glint that links LLVM (interp/native/compiler_interface.h says why).
//
// Each op is spelled with the formula interp/float_kernels.h gives it, in the
// same order of IEEE operations, so a region's results have the executor's
// bits: no fast-math flag is set, multiplies and adds are never fused
// (FPOpFusion::Strict), and the functions say the FPU flushes denormals, as
// the executor's float runs set it (interp/float_environment.h).
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/ExecutionEngine/Orc/ThreadSafeModule.h>
#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Intrinsics.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Support/Host.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>

#include "interp/native/compiler_interface.h"

namespace glint::native {
namespace {

constexpr unsigned kWidth = 8;     // lanes per vector
constexpr unsigned kLanes = 64;    // the executor's kBatchLanes
constexpr unsigned kChunks = kLanes / kWidth;

// One region's body, emitted into a loop over the batch's chunks: the
// current value of each register it has read or written (raw 32-bit lanes),
// and which of them it wrote.
class RegionEmitter {
 public:
  // `active` is the chunk's mask of lanes the region runs for; each if's
  // branches set `branch_taken[k]` (i32 on the stack) where a lane took
  // branch k, counted in the order the region opens them.
  RegionEmitter(llvm::IRBuilder<>& builder, llvm::Value* registers, llvm::Value* lane_offset, llvm::Value* active,
                const std::vector<llvm::Value*>& branch_taken)
      : builder_(builder),
        registers_(registers),
        lane_offset_(lane_offset),
        active_(active),
        branch_taken_(branch_taken) {
    int_vector_ = llvm::FixedVectorType::get(builder.getInt32Ty(), kWidth);
    float_vector_ = llvm::FixedVectorType::get(builder.getFloatTy(), kWidth);
  }

  void emit(const Instruction& in);
  // Stores every register the region wrote but those of `span.unstored`;
  // `keep` (null when every lane is active) says which lanes take the new value.
  void store_written(llvm::Value* keep, const RegionSpan& span);

 private:
  llvm::Value* address(uint32_t reg) {
    llvm::Value* index = builder_.CreateAdd(builder_.getInt64(static_cast<uint64_t>(reg) * kLanes), lane_offset_);
    llvm::Value* element = builder_.CreateInBoundsGEP(builder_.getInt32Ty(), registers_, index);
    return builder_.CreateBitCast(element, llvm::PointerType::getUnqual(int_vector_));
  }
  llvm::Value* bits(uint32_t reg) {
    auto found = values_.find(reg);
    if (found != values_.end()) return found->second;
    llvm::Value* loaded = builder_.CreateAlignedLoad(int_vector_, address(reg), llvm::MaybeAlign(4));
    values_[reg] = loaded;
    return loaded;
  }
  llvm::Value* real(uint32_t reg) { return builder_.CreateBitCast(bits(reg), float_vector_); }
  void write_bits(uint32_t reg, llvm::Value* value) {
    values_[reg] = value;
    written_.insert(reg);
  }
  void write_real(uint32_t reg, llvm::Value* value) { write_bits(reg, builder_.CreateBitCast(value, int_vector_)); }
  void write_truth(uint32_t reg, llvm::Value* truth) { write_bits(reg, builder_.CreateZExt(truth, int_vector_)); }

  llvm::Value* splat(float value) {
    return llvm::ConstantVector::getSplat(llvm::ElementCount::getFixed(kWidth),
                                          llvm::ConstantFP::get(builder_.getFloatTy(), value));
  }
  llvm::Value* splat_int(uint32_t value) {
    return llvm::ConstantVector::getSplat(llvm::ElementCount::getFixed(kWidth), builder_.getInt32(value));
  }
  llvm::Value* truth(llvm::Value* int_bits) { return builder_.CreateICmpNE(int_bits, splat_int(0)); }
  llvm::Value* unary(llvm::Intrinsic::ID id, llvm::Value* x) { return builder_.CreateUnaryIntrinsic(id, x); }
  llvm::Value* fmul(llvm::Value* x, llvm::Value* y) { return builder_.CreateFMul(x, y); }
  llvm::Value* fadd(llvm::Value* x, llvm::Value* y) { return builder_.CreateFAdd(x, y); }
  llvm::Value* fsub(llvm::Value* x, llvm::Value* y) { return builder_.CreateFSub(x, y); }
  llvm::Value* fdiv(llvm::Value* x, llvm::Value* y) { return builder_.CreateFDiv(x, y); }
  llvm::Value* select(llvm::Value* c, llvm::Value* x, llvm::Value* y) { return builder_.CreateSelect(c, x, y); }

  // float_kernels.h's denormal_as_zero: a zero exponent clears all but the sign.
  llvm::Value* denormal_as_zero(llvm::Value* x) {
    llvm::Value* raw = builder_.CreateBitCast(x, int_vector_);
    llvm::Value* zero_exponent = builder_.CreateICmpEQ(builder_.CreateAnd(raw, splat_int(0x7f800000u)), splat_int(0));
    llvm::Value* cleared = builder_.CreateAnd(raw, splat_int(0x80000000u));
    return builder_.CreateBitCast(select(zero_exponent, cleared, raw), float_vector_);
  }
  llvm::Value* min_real(llvm::Value* x, llvm::Value* y) {
    llvm::Value* chosen = denormal_as_zero(select(builder_.CreateFCmpOLT(x, y), x, y));
    return select(builder_.CreateFCmpUNO(y, y), x, chosen);
  }
  llvm::Value* max_real(llvm::Value* x, llvm::Value* y) {
    llvm::Value* chosen = denormal_as_zero(select(builder_.CreateFCmpOGT(x, y), x, y));
    return select(builder_.CreateFCmpUNO(y, y), x, chosen);
  }
  llvm::Value* clamp_real(llvm::Value* x, llvm::Value* low, llvm::Value* high) {
    return min_real(max_real(x, low), high);
  }
  // floor_real and ceil_real: the 2^23 trick, corrected by one, sign kept.
  llvm::Value* round_whole(llvm::Value* x, bool up) {
    constexpr float kFirstWholeOnly = 8388608.0f;
    llvm::Value* shift = builder_.CreateBinaryIntrinsic(llvm::Intrinsic::copysign, splat(kFirstWholeOnly), x);
    llvm::Value* rounded = fsub(fadd(x, shift), shift);
    llvm::Value* corrected =
        up ? select(builder_.CreateFCmpOLT(rounded, x), fadd(rounded, splat(1.0f)), rounded)
           : select(builder_.CreateFCmpOGT(rounded, x), fsub(rounded, splat(1.0f)), rounded);
    llvm::Value* small = builder_.CreateFCmpOLT(unary(llvm::Intrinsic::fabs, x), splat(kFirstWholeOnly));
    return select(small, builder_.CreateBinaryIntrinsic(llvm::Intrinsic::copysign, corrected, x), x);
  }
  llvm::Value* inverse_sqrt(llvm::Value* x) { return fdiv(splat(1.0f), unary(llvm::Intrinsic::sqrt, x)); }
  // lane_dot: the products, then the sums left to right.
  llvm::Value* dot(uint32_t a, uint32_t b, int components) {
    llvm::Value* sum = fmul(real(a), real(b));
    for (int k = 1; k < components; ++k) sum = fadd(sum, fmul(real(a + k), real(b + k)));
    return sum;
  }

  // An open if: the lanes on each side, and the registers' values before it
  // and at the end of its then-branch.
  struct OpenIf {
    llvm::Value* entry = nullptr;
    llvm::Value* then_lanes = nullptr;
    llvm::Value* else_lanes = nullptr;
    std::map<uint32_t, llvm::Value*> before;
    std::map<uint32_t, llvm::Value*> after_then;
    bool in_else = false;
  };
  void begin_if(uint32_t condition);
  void begin_else();
  void end_if();
  // branch_taken[branch] |= (some lane of `lanes` is set).
  void note_taken(int branch, llvm::Value* lanes) {
    llvm::Value* any = builder_.CreateICmpNE(builder_.CreateBitCast(lanes, builder_.getIntNTy(kWidth)),
                                             builder_.getIntN(kWidth, 0));
    llvm::Value* flag = branch_taken_[static_cast<size_t>(branch)];
    llvm::Value* taken = builder_.CreateLoad(builder_.getInt32Ty(), flag);
    builder_.CreateStore(builder_.CreateOr(taken, builder_.CreateZExt(any, builder_.getInt32Ty())), flag);
  }

  llvm::IRBuilder<>& builder_;
  llvm::Value* registers_;
  llvm::Value* lane_offset_;
  llvm::Value* active_;
  const std::vector<llvm::Value*>& branch_taken_;
  std::vector<OpenIf> open_ifs_;
  int next_branch_ = 0;
  llvm::FixedVectorType* int_vector_;
  llvm::FixedVectorType* float_vector_;
  std::map<uint32_t, llvm::Value*> values_;
  std::set<uint32_t> written_;
};

// The then-branch runs on entry & condition, the else-branch on entry &
// !condition (the executor's held and remaining lanes). Each branch
// computes every lane; end_if keeps, per lane, the value of the branch the
// lane took, or the value from before the if where that branch left the
// register alone, so a lane that took neither keeps its own.
void RegionEmitter::begin_if(uint32_t condition) {
  OpenIf opened;
  opened.entry = active_;
  llvm::Value* truth_of = truth(bits(condition));
  opened.then_lanes = builder_.CreateAnd(active_, truth_of);
  opened.else_lanes = builder_.CreateAnd(active_, builder_.CreateNot(truth_of));
  opened.before = values_;
  note_taken(next_branch_++, opened.then_lanes);
  active_ = opened.then_lanes;
  open_ifs_.push_back(std::move(opened));
}

void RegionEmitter::begin_else() {
  OpenIf& open = open_ifs_.back();
  open.after_then = values_;
  open.in_else = true;
  values_ = open.before;
  note_taken(next_branch_++, open.else_lanes);
  active_ = open.else_lanes;
}

void RegionEmitter::end_if() {
  OpenIf open = std::move(open_ifs_.back());
  open_ifs_.pop_back();
  const std::map<uint32_t, llvm::Value*> after_else = open.in_else ? values_ : open.before;
  const std::map<uint32_t, llvm::Value*> after_then = open.in_else ? open.after_then : values_;
  values_ = open.before;
  // A register neither branch wrote before the if still holds, in memory, its value from before the region.
  auto value_in = [&](const std::map<uint32_t, llvm::Value*>& branch, uint32_t reg) {
    auto found = branch.find(reg);
    return found != branch.end() ? found->second : bits(reg);
  };
  std::set<uint32_t> changed;
  for (const auto& [reg, value] : after_then) {
    auto was = open.before.find(reg);
    if (was == open.before.end() || was->second != value) changed.insert(reg);
  }
  for (const auto& [reg, value] : after_else) {
    auto was = open.before.find(reg);
    if (was == open.before.end() || was->second != value) changed.insert(reg);
  }
  for (uint32_t reg : changed) {
    llvm::Value* then_value = value_in(after_then, reg);
    llvm::Value* else_value = value_in(after_else, reg);
    values_[reg] = then_value == else_value ? then_value : select(open.then_lanes, then_value, else_value);
  }
  active_ = open.entry;
}

void RegionEmitter::emit(const Instruction& in) {
  const uint32_t dst = in.dst;
  switch (in.op) {
    case Op::Nop:
    case Op::Statement: return;
    case Op::IfBegin: begin_if(in.a); return;
    case Op::Else: begin_else(); return;
    case Op::EndIf: end_if(); return;
    // A whole call whose one return stands just before its endcall leaves
    // every lane where it was (find_regions admits no other).
    case Op::CallBegin:
    case Op::Return:
    case Op::CallEnd: return;
    case Op::Move: write_bits(dst, bits(in.a)); return;
    case Op::Select: write_bits(dst, select(truth(bits(in.a)), bits(in.b), bits(in.c))); return;
    case Op::FloatNegate: write_real(dst, builder_.CreateFNeg(real(in.a))); return;
    case Op::FloatAdd: write_real(dst, fadd(real(in.a), real(in.b))); return;
    case Op::FloatSubtract: write_real(dst, fsub(real(in.a), real(in.b))); return;
    case Op::FloatMultiply: write_real(dst, fmul(real(in.a), real(in.b))); return;
    case Op::FloatDivide: write_real(dst, fdiv(real(in.a), real(in.b))); return;
    case Op::Radians: write_real(dst, fmul(real(in.a), splat(static_cast<float>(0.017453292519943295)))); return;
    case Op::Degrees: write_real(dst, fmul(real(in.a), splat(static_cast<float>(57.29577951308232)))); return;
    case Op::Sqrt: write_real(dst, unary(llvm::Intrinsic::sqrt, real(in.a))); return;
    case Op::InverseSqrt: write_real(dst, inverse_sqrt(real(in.a))); return;
    case Op::Abs: write_real(dst, unary(llvm::Intrinsic::fabs, real(in.a))); return;
    case Op::Sign: {
      llvm::Value* x = real(in.a);
      llvm::Value* negative = select(builder_.CreateFCmpOLT(x, splat(0.0f)), splat(-1.0f), splat(0.0f));
      write_real(dst, select(builder_.CreateFCmpOGT(x, splat(0.0f)), splat(1.0f), negative));
      return;
    }
    case Op::Floor: write_real(dst, round_whole(real(in.a), false)); return;
    case Op::Ceil: write_real(dst, round_whole(real(in.a), true)); return;
    case Op::Fract: {
      llvm::Value* x = real(in.a);
      write_real(dst, fsub(x, round_whole(x, false)));
      return;
    }
    case Op::Mod: {
      llvm::Value* x = real(in.a);
      llvm::Value* y = real(in.b);
      write_real(dst, fsub(x, fmul(y, round_whole(fdiv(x, y), false))));
      return;
    }
    case Op::Min: write_real(dst, min_real(real(in.a), real(in.b))); return;
    case Op::Max: write_real(dst, max_real(real(in.a), real(in.b))); return;
    case Op::Clamp: write_real(dst, clamp_real(real(in.a), real(in.b), real(in.c))); return;
    case Op::Mix: {
      llvm::Value* x = real(in.a);
      write_real(dst, fadd(x, fmul(real(in.c), fsub(real(in.b), x))));
      return;
    }
    case Op::Step:
      write_real(dst, select(builder_.CreateFCmpOGE(real(in.b), real(in.a)), splat(1.0f), splat(0.0f)));
      return;
    case Op::Smoothstep: {
      llvm::Value* edge0 = real(in.a);
      llvm::Value* t = clamp_real(fdiv(fsub(real(in.c), edge0), fsub(real(in.b), edge0)), splat(0.0f), splat(1.0f));
      write_real(dst, fmul(t, fmul(t, fsub(splat(3.0f), fmul(splat(2.0f), t)))));
      return;
    }
    case Op::FloatLess: write_truth(dst, builder_.CreateFCmpOLT(real(in.a), real(in.b))); return;
    case Op::FloatLessEqual: write_truth(dst, builder_.CreateFCmpOLE(real(in.a), real(in.b))); return;
    case Op::FloatGreater: write_truth(dst, builder_.CreateFCmpOGT(real(in.a), real(in.b))); return;
    case Op::FloatGreaterEqual: write_truth(dst, builder_.CreateFCmpOGE(real(in.a), real(in.b))); return;
    case Op::FloatEqual: write_truth(dst, builder_.CreateFCmpOEQ(real(in.a), real(in.b))); return;
    case Op::FloatNotEqual: write_truth(dst, builder_.CreateFCmpUNE(real(in.a), real(in.b))); return;
    case Op::IntNegate: write_bits(dst, builder_.CreateSub(splat_int(0), bits(in.a))); return;
    case Op::IntAdd: write_bits(dst, builder_.CreateAdd(bits(in.a), bits(in.b))); return;
    case Op::IntSubtract: write_bits(dst, builder_.CreateSub(bits(in.a), bits(in.b))); return;
    case Op::IntMultiply: write_bits(dst, builder_.CreateMul(bits(in.a), bits(in.b))); return;
    case Op::IntLess: write_truth(dst, builder_.CreateICmpSLT(bits(in.a), bits(in.b))); return;
    case Op::IntLessEqual: write_truth(dst, builder_.CreateICmpSLE(bits(in.a), bits(in.b))); return;
    case Op::IntGreater: write_truth(dst, builder_.CreateICmpSGT(bits(in.a), bits(in.b))); return;
    case Op::IntGreaterEqual: write_truth(dst, builder_.CreateICmpSGE(bits(in.a), bits(in.b))); return;
    case Op::IntEqual: write_truth(dst, builder_.CreateICmpEQ(bits(in.a), bits(in.b))); return;
    case Op::IntNotEqual: write_truth(dst, builder_.CreateICmpNE(bits(in.a), bits(in.b))); return;
    case Op::BoolAnd: write_truth(dst, builder_.CreateAnd(truth(bits(in.a)), truth(bits(in.b)))); return;
    case Op::BoolOr: write_truth(dst, builder_.CreateOr(truth(bits(in.a)), truth(bits(in.b)))); return;
    case Op::BoolXor: write_truth(dst, builder_.CreateXor(truth(bits(in.a)), truth(bits(in.b)))); return;
    case Op::BoolNot: write_truth(dst, builder_.CreateICmpEQ(bits(in.a), splat_int(0))); return;
    case Op::IntToFloat: write_real(dst, builder_.CreateSIToFP(bits(in.a), float_vector_)); return;
    case Op::FloatToInt: {
      // real_to_int: cvttps2dq's INT32_MIN for NaN and out-of-range values.
      llvm::Value* x = real(in.a);
      llvm::Value* in_range = builder_.CreateAnd(builder_.CreateFCmpOGE(x, splat(-2147483648.0f)),
                                                 builder_.CreateFCmpOLT(x, splat(2147483648.0f)));
      llvm::Value* truncated = builder_.CreateFPToSI(select(in_range, x, splat(0.0f)), int_vector_);
      write_bits(dst, select(in_range, truncated, splat_int(0x80000000u)));
      return;
    }
    case Op::BoolToFloat: write_real(dst, select(truth(bits(in.a)), splat(1.0f), splat(0.0f))); return;
    case Op::FloatToBool: write_truth(dst, builder_.CreateFCmpUNE(real(in.a), splat(0.0f))); return;
    case Op::IntToBool: write_truth(dst, truth(bits(in.a))); return;
    case Op::Dot: write_real(dst, dot(in.a, in.b, in.imm)); return;
    case Op::Normalize: {
      llvm::Value* scale = inverse_sqrt(dot(in.a, in.a, in.imm));
      std::vector<llvm::Value*> results;
      for (int k = 0; k < in.imm; ++k) results.push_back(fmul(real(in.a + k), scale));
      for (int k = 0; k < in.imm; ++k) write_real(dst + k, results[k]);
      return;
    }
    case Op::MultiplyAdd: write_real(dst, fadd(fmul(real(in.a), real(in.b)), real(in.c))); return;
    case Op::MultiplySubtract: write_real(dst, fsub(fmul(real(in.a), real(in.b)), real(in.c))); return;
    case Op::SubtractProduct: write_real(dst, fsub(real(in.c), fmul(real(in.a), real(in.b)))); return;
    default: return;  // compiled_region_supports() keeps other ops out of regions
  }
}

void RegionEmitter::store_written(llvm::Value* keep, const RegionSpan& span) {
  const std::set<uint32_t> unstored(span.unstored, span.unstored + span.unstored_count);
  for (uint32_t reg : written_) {
    if (unstored.count(reg) != 0) continue;
    llvm::Value* value = values_[reg];
    llvm::Value* target = address(reg);
    if (keep != nullptr) {
      llvm::Value* old = builder_.CreateAlignedLoad(int_vector_, target, llvm::MaybeAlign(4));
      value = select(keep, value, old);
    }
    builder_.CreateAlignedStore(value, target, llvm::MaybeAlign(4));
  }
}

// The steps a region counts: `always` wherever it runs, and branch k's
// only when some lane took it; branches numbered as the region opens them.
struct RegionSteps {
  uint64_t always = 0;
  std::vector<uint64_t> branch;
};

// An if and its else are counted where the if is: the executor reaches
// the else or the endif whether or not a lane took the then-branch.
RegionSteps count_steps(const Instruction* code, const uint32_t* steps, RegionSpan span) {
  RegionSteps counted;
  std::vector<int> open;  // the innermost branch last; none at the top
  auto count = [&](uint64_t value) {
    if (open.empty()) counted.always += value;
    else counted.branch[static_cast<size_t>(open.back())] += value;
  };
  for (uint32_t pc = span.first_pc; pc < span.end_pc; ++pc) {
    const Op op = code[pc].op;
    if (op == Op::Else || op == Op::EndIf) open.pop_back();
    count(steps[pc]);
    if (op == Op::IfBegin || op == Op::Else) {
      open.push_back(static_cast<int>(counted.branch.size()));
      counted.branch.push_back(0);
    }
  }
  return counted;
}

// u64 region(i32* registers, u64 active_lanes, i32 all_active): the body
// runs in one of two loops over the chunks, storing every lane or
// blending by active_lanes, and the function returns the steps counted.
void emit_region_function(llvm::Module& module, const std::string& name, const Instruction* code,
                          const uint32_t* steps, RegionSpan span) {
  llvm::LLVMContext& context = module.getContext();
  llvm::IRBuilder<> builder(context);
  llvm::Type* int_pointer = llvm::PointerType::getUnqual(builder.getInt32Ty());
  llvm::FunctionType* type = llvm::FunctionType::get(
      builder.getInt64Ty(), {int_pointer, builder.getInt64Ty(), builder.getInt32Ty()}, false);
  llvm::Function* function = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, module);
  function->addFnAttr("denormal-fp-math", "preserve-sign,preserve-sign");
  function->addFnAttr("denormal-fp-math-f32", "preserve-sign,preserve-sign");
  function->addFnAttr(llvm::Attribute::NoUnwind);
  llvm::Value* registers = function->getArg(0);
  llvm::Value* active_lanes = function->getArg(1);
  llvm::Value* all_active = function->getArg(2);
  const RegionSteps counted = count_steps(code, steps, span);

  llvm::BasicBlock* entry = llvm::BasicBlock::Create(context, "entry", function);
  llvm::BasicBlock* exit = llvm::BasicBlock::Create(context, "exit", function);
  builder.SetInsertPoint(entry);
  std::vector<llvm::Value*> branch_taken;
  for (size_t branch = 0; branch < counted.branch.size(); ++branch) {
    llvm::Value* flag = builder.CreateAlloca(builder.getInt32Ty());
    builder.CreateStore(builder.getInt32(0), flag);
    branch_taken.push_back(flag);
  }
  llvm::BasicBlock* loops[2] = {llvm::BasicBlock::Create(context, "unmasked", function),
                                llvm::BasicBlock::Create(context, "masked", function)};
  builder.CreateCondBr(builder.CreateICmpNE(all_active, builder.getInt32(0)), loops[0], loops[1]);
  for (int masked = 0; masked < 2; ++masked) {
    builder.SetInsertPoint(loops[masked]);
    llvm::PHINode* chunk = builder.CreatePHI(builder.getInt64Ty(), 2);
    chunk->addIncoming(builder.getInt64(0), entry);
    llvm::Value* lane_offset = builder.CreateMul(chunk, builder.getInt64(kWidth));
    // This chunk's eight bits of active_lanes, one per lane.
    llvm::Value* chunk_bits = builder.CreateTrunc(builder.CreateLShr(active_lanes, lane_offset), builder.getIntNTy(kWidth));
    llvm::Value* active = builder.CreateBitCast(chunk_bits, llvm::FixedVectorType::get(builder.getInt1Ty(), kWidth));
    RegionEmitter emitter(builder, registers, lane_offset, active, branch_taken);
    for (uint32_t pc = span.first_pc; pc < span.end_pc; ++pc) emitter.emit(code[pc]);
    emitter.store_written(masked != 0 ? active : nullptr, span);
    llvm::Value* next = builder.CreateAdd(chunk, builder.getInt64(1));
    chunk->addIncoming(next, builder.GetInsertBlock());
    builder.CreateCondBr(builder.CreateICmpULT(next, builder.getInt64(kChunks)), loops[masked], exit);
  }
  builder.SetInsertPoint(exit);
  llvm::Value* total = builder.getInt64(counted.always);
  for (size_t branch = 0; branch < counted.branch.size(); ++branch) {
    if (counted.branch[branch] == 0) continue;
    llvm::Value* taken = builder.CreateLoad(builder.getInt32Ty(), branch_taken[branch]);
    llvm::Value* steps_if_taken = builder.CreateMul(builder.CreateZExt(taken, builder.getInt64Ty()),
                                                    builder.getInt64(counted.branch[branch]));
    total = builder.CreateAdd(total, steps_if_taken);
  }
  builder.CreateRet(total);
}

// One JIT for the process: compiled code lives as long as the process, as
// the executor's cache of it does (interp/native_code.cpp).
struct Jit {
  std::unique_ptr<llvm::orc::LLJIT> jit;
  std::string failure;
  std::string description;
  uint64_t next_module = 0;
};

Jit& process_jit() {
  static Jit* jit = [] {
    auto* made = new Jit;
    llvm::InitializeNativeTarget();
    llvm::InitializeNativeTargetAsmPrinter();
    llvm::Expected<llvm::orc::JITTargetMachineBuilder> machine = llvm::orc::JITTargetMachineBuilder::detectHost();
    if (!machine) {
      made->failure = "LLVM cannot describe this CPU: " + llvm::toString(machine.takeError());
      return made;
    }
    machine->setCodeGenOptLevel(llvm::CodeGenOpt::Default);
    machine->getOptions().AllowFPOpFusion = llvm::FPOpFusion::Strict;
    // LLVM 14 names CPUs newer than itself "generic", with their features.
    const std::string features = machine->getFeatures().getString();
    const char* vectors = features.find("+avx512f") != std::string::npos ? "AVX-512"
                          : features.find("+avx2") != std::string::npos  ? "AVX2"
                                                                         : "SSE2";
    made->description = "LLVM " LLVM_VERSION_STRING " for " + machine->getCPU() + " with " + vectors;
    llvm::Expected<std::unique_ptr<llvm::orc::LLJIT>> built =
        llvm::orc::LLJITBuilder().setJITTargetMachineBuilder(std::move(*machine)).create();
    if (!built) {
      made->failure = "LLVM's JIT did not start: " + llvm::toString(built.takeError());
      return made;
    }
    made->jit = std::move(*built);
    return made;
  }();
  return *jit;
}

std::mutex& compile_mutex() {
  static std::mutex mutex;
  return mutex;
}

void write_message(char* message, size_t size, const std::string& text) {
  if (size == 0) return;
  std::snprintf(message, size, "%s", text.c_str());
}

}  // namespace
}  // namespace glint::native

extern "C" __attribute__((visibility("default"))) int glint_native_compile_regions(
    const glint::Instruction* code, const uint32_t* steps, const glint::native::RegionSpan* spans, size_t span_count,
    glint::native::RegionFunction* functions, char* message, size_t message_size) {
  using namespace glint::native;
  std::lock_guard<std::mutex> lock(compile_mutex());
  Jit& jit = process_jit();
  if (!jit.jit) {
    write_message(message, message_size, jit.failure);
    return 1;
  }
  auto context = std::make_unique<llvm::LLVMContext>();
  const std::string prefix = "glint_region_" + std::to_string(jit.next_module++) + "_";
  auto module = std::make_unique<llvm::Module>(prefix, *context);
  module->setDataLayout(jit.jit->getDataLayout());
  for (size_t i = 0; i < span_count; ++i) emit_region_function(*module, prefix + std::to_string(i), code, steps, spans[i]);
  std::string problems;
  llvm::raw_string_ostream stream(problems);
  if (llvm::verifyModule(*module, &stream)) {
    write_message(message, message_size, "the compiled region is malformed: " + stream.str());
    return 1;
  }
  if (llvm::Error error = jit.jit->addIRModule(llvm::orc::ThreadSafeModule(std::move(module), std::move(context)))) {
    write_message(message, message_size, "LLVM did not take the region: " + llvm::toString(std::move(error)));
    return 1;
  }
  for (size_t i = 0; i < span_count; ++i) {
    auto symbol = jit.jit->lookup(prefix + std::to_string(i));
    if (!symbol) {
      write_message(message, message_size, "LLVM did not compile the region: " + llvm::toString(symbol.takeError()));
      return 1;
    }
    functions[i] = reinterpret_cast<RegionFunction>(symbol->getAddress());
  }
  return 0;
}

extern "C" __attribute__((visibility("default"))) uint64_t glint_native_interface_fingerprint() {
  return glint::native::interface_fingerprint();
}

extern "C" __attribute__((visibility("default"))) const char* glint_native_describe() {
  glint::native::Jit& jit = glint::native::process_jit();
  static const std::string line = jit.jit ? jit.description : "none (" + jit.failure + ")";
  return line.c_str();
}
