#include "interp/native_code.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>
#include <unordered_map>

#include "interp/op_writes.h"

namespace glint::native {
namespace {

// A region computes with this many ops or more (an if, else or endif
// counts, as the masks it saves); with fewer it saves less than its call
// costs. Moves do not count: a region copies a register as the executor
// does (the lecture's Gouraud fragment shader, four moves, drew 10% slower
// as a region).
constexpr int kMinimumRegionOps = 3;

// The opened module's two functions, or why there are none.
struct Module {
  CompileRegions compile = nullptr;
  DescribeCompiler describe = nullptr;
  std::string failure;
};

std::string folder_of_this_program() {
  char path[4096];
  const ssize_t length = readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) return {};
  std::string_view whole(path, static_cast<size_t>(length));
  const size_t slash = whole.rfind('/');
  return slash == std::string_view::npos ? std::string() : std::string(whole.substr(0, slash));
}

// Next to the program first (build/glint, build/*_test), then the build
// folder this was compiled in.
const Module& module() {
  static const Module opened = [] {
    Module result;
    std::vector<std::string> candidates = {folder_of_this_program() + "/" + kModuleFileName};
#ifdef GLINT_NATIVE_MODULE_DIR
    const std::string built = std::string(GLINT_NATIVE_MODULE_DIR) + "/" + kModuleFileName;
    if (built != candidates.front()) candidates.push_back(built);
#endif
    std::string errors;
    for (const std::string& candidate : candidates) {
      void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        const char* error = dlerror();
        errors += std::string(errors.empty() ? "" : "; ") + (error != nullptr ? error : candidate);
        continue;
      }
      const auto fingerprint = reinterpret_cast<InterfaceFingerprint>(dlsym(handle, kInterfaceFingerprintSymbol));
      if (fingerprint == nullptr || fingerprint() != interface_fingerprint()) {
        errors += std::string(errors.empty() ? "" : "; ") + candidate + " was built from other sources than glint";
        dlclose(handle);
        continue;
      }
      result.compile = reinterpret_cast<CompileRegions>(dlsym(handle, kCompileRegionsSymbol));
      result.describe = reinterpret_cast<DescribeCompiler>(dlsym(handle, kDescribeCompilerSymbol));
      if (result.compile != nullptr && result.describe != nullptr) return result;
      result.compile = nullptr;
      errors += std::string(errors.empty() ? "" : "; ") + candidate + " lacks the compiler's functions";
    }
    result.failure = std::string(kModuleFileName) + " could not be opened: " + errors;
    return result;
  }();
  return opened;
}

// What makes two codes compile to the same functions: every field a
// region's formula reads, and the step counts the budget charges.
bool same_instruction(const Instruction& x, const Instruction& y) {
  return x.op == y.op && x.dst == y.dst && x.a == y.a && x.b == y.b && x.c == y.c && x.d == y.d && x.imm == y.imm;
}

uint64_t hash_code(const Instruction* code, uint32_t size, const uint32_t* steps) {
  uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](uint64_t value) { hash = (hash ^ value) * 1099511628211ull; };
  for (uint32_t pc = 0; pc < size; ++pc) {
    const Instruction& in = code[pc];
    mix(static_cast<uint64_t>(in.op));
    mix(in.dst);
    mix(in.a);
    mix(in.b);
    mix(in.c);
    mix(in.d);
    mix(static_cast<uint32_t>(in.imm));
    mix(steps[pc]);
  }
  return hash;
}

// A code's regions with the registers each leaves unstored, which the
// compiled functions depend on as much as on the code.
struct PlannedRegions {
  std::vector<RegionSpan> spans;
  std::vector<std::vector<uint32_t>> unstored;  // per span; spans point into these

  bool operator==(const PlannedRegions& other) const {
    if (spans.size() != other.spans.size() || unstored != other.unstored) return false;
    for (size_t i = 0; i < spans.size(); ++i) {
      if (spans[i].first_pc != other.spans[i].first_pc || spans[i].end_pc != other.spans[i].end_pc) return false;
    }
    return true;
  }
};

PlannedRegions plan_regions(const Program& program, const Instruction* code, uint32_t size) {
  PlannedRegions plan;
  plan.spans = find_regions(code, size);
  const std::vector<RegisterUse> uses = register_uses(program, std::vector<Instruction>(code, code + size));
  for (const RegionSpan& span : plan.spans) plan.unstored.push_back(unstored_registers(uses, code, span));
  for (size_t i = 0; i < plan.spans.size(); ++i) {
    plan.spans[i].unstored = plan.unstored[i].data();
    plan.spans[i].unstored_count = static_cast<uint32_t>(plan.unstored[i].size());
  }
  return plan;
}

struct CacheEntry {
  std::vector<Instruction> code;
  std::vector<uint32_t> steps;
  PlannedRegions plan;
  std::shared_ptr<const CompiledCode> compiled;  // null: compiling failed, or nothing to compile
};

std::mutex cache_mutex;
std::unordered_map<uint64_t, std::vector<CacheEntry>> cache;
std::string last_failure;  // guarded by cache_mutex

std::shared_ptr<const CompiledCode> compile(const Instruction* code, uint32_t size, const uint32_t* steps,
                                            const PlannedRegions& plan) {
  const std::vector<RegionSpan>& spans = plan.spans;
  if (spans.empty()) return nullptr;
  const Module& opened = module();
  if (opened.compile == nullptr) return nullptr;
  std::vector<RegionFunction> functions(spans.size(), nullptr);
  char message[512] = {};
  if (opened.compile(code, steps, spans.data(), spans.size(), functions.data(), message, sizeof message) != 0) {
    last_failure = message;
    return nullptr;
  }
  std::vector<int32_t> region_at_pc(size, -1);
  std::vector<CompiledRegion> regions;
  for (size_t i = 0; i < spans.size(); ++i) {
    uint64_t region_steps = 0;
    for (uint32_t pc = spans[i].first_pc; pc < spans[i].end_pc; ++pc) region_steps += steps[pc];
    region_at_pc[spans[i].first_pc] = static_cast<int32_t>(i);
    regions.push_back(CompiledRegion{spans[i].end_pc, region_steps, functions[i]});
  }
  return std::make_shared<const CompiledCode>(std::move(region_at_pc), std::move(regions));
}

}  // namespace

// A region starts anywhere and grows while its ops are supported and every
// else, endif and endcall in it closes what it opened; it ends after its
// last point outside all of them. A return must be its call's last op
// outside the call's ifs, so that every lane that entered the call goes on
// at its endcall. Scanning goes on after what stopped it: past an op the
// executor runs, or inside the construct left open.
std::vector<RegionSpan> find_regions(const Instruction* code, uint32_t size) {
  std::vector<RegionSpan> spans;
  uint32_t pc = 0;
  while (pc < size) {
    const uint32_t first = pc;
    std::vector<Op> open;  // IfBegin or CallBegin, innermost last
    int counted = 0, counted_when_closed = 0;
    uint32_t closed_end = pc;
    for (; pc < size; ++pc) {
      const Op op = code[pc].op;
      if (!compiled_region_supports(op)) break;
      const bool closes = op == Op::Else || op == Op::EndIf || op == Op::CallEnd;
      if (closes && open.empty()) break;
      if (op == Op::Return &&
          (open.empty() || open.back() != Op::CallBegin || pc + 1 >= size || code[pc + 1].op != Op::CallEnd)) {
        break;
      }
      if (op == Op::EndIf || op == Op::CallEnd) open.pop_back();
      if (op == Op::IfBegin || op == Op::CallBegin) open.push_back(op);
      counted += op != Op::Nop && op != Op::Statement && op != Op::Move;
      if (open.empty()) {
        closed_end = pc + 1;
        counted_when_closed = counted;
      }
    }
    if (counted_when_closed >= kMinimumRegionOps) spans.push_back(RegionSpan{first, closed_end});
    pc = !open.empty() ? closed_end + 1 : pc + 1;
  }
  return spans;
}

std::vector<uint32_t> unstored_registers(const std::vector<RegisterUse>& uses, const Instruction* code,
                                         const RegionSpan& span) {
  // A write inside an if does not reach the lanes that skipped it, which
  // read on what the register held before: only writes outside every if
  // make later reads the region's own.
  std::set<uint32_t> written, written_for_every_lane;
  std::vector<uint32_t> read_after_write(uses.size(), 0);
  std::vector<bool> read_before_write(uses.size(), false);
  int depth = 0;
  for (uint32_t pc = span.first_pc; pc < span.end_pc; ++pc) {
    const Instruction& instruction = code[pc];
    const uint32_t sources[] = {instruction.a, instruction.b, instruction.c, instruction.d};
    for (int k = 0; k < op_source_count(instruction.op); ++k) {
      if (sources[k] >= uses.size()) continue;
      if (written_for_every_lane.count(sources[k]) != 0) ++read_after_write[sources[k]];
      else read_before_write[sources[k]] = true;
    }
    registers_written(instruction).for_each([&](uint32_t reg) {
      written.insert(reg);
      if (depth == 0) written_for_every_lane.insert(reg);
    });
    depth += instruction.op == Op::IfBegin ? 1 : instruction.op == Op::EndIf ? -1 : 0;
  }
  std::vector<uint32_t> unstored;
  for (uint32_t reg : written) {
    if (reg >= uses.size()) continue;
    const RegisterUse& use = uses[reg];
    if (!use.output && !use.ranged && !read_before_write[reg] && read_after_write[reg] == use.reads) {
      unstored.push_back(reg);
    }
  }
  return unstored;
}

namespace {

// What GLINT_KERNELS and GLINT_MACHINE_CODE ask, read once; none when unset.
std::optional<CompilePolicy> environment_policy() {
  static const std::optional<CompilePolicy> policy = []() -> std::optional<CompilePolicy> {
    const char* kernels = std::getenv("GLINT_KERNELS");
    if (kernels != nullptr && std::string_view(kernels) == "baseline") return CompilePolicy::Off;
    const char* chosen = std::getenv("GLINT_MACHINE_CODE");
    if (chosen == nullptr) return std::nullopt;
    const std::string_view value(chosen);
    if (value == "off") return CompilePolicy::Off;
    if (value == "now") return CompilePolicy::Now;
    if (value == "auto") return CompilePolicy::AfterWarmUp;
    return std::nullopt;
  }();
  return policy;
}

}  // namespace

CompilePolicy compile_policy(CompilePolicy asked) { return environment_policy().value_or(asked); }

std::shared_ptr<const CompiledCode> compiled_code_for(const Program& program, const Instruction* code, uint32_t size,
                                                      const uint32_t* steps, bool compile_if_new) {
  const uint64_t hash = hash_code(code, size, steps);
  PlannedRegions plan = plan_regions(program, code, size);
  std::lock_guard<std::mutex> lock(cache_mutex);
  std::vector<CacheEntry>& bucket = cache[hash];
  for (const CacheEntry& entry : bucket) {
    if (entry.code.size() != size || !(entry.plan == plan)) continue;
    bool same = true;
    for (uint32_t pc = 0; pc < size && same; ++pc) {
      same = same_instruction(entry.code[pc], code[pc]) && entry.steps[pc] == steps[pc];
    }
    if (same) return entry.compiled;
  }
  if (!compile_if_new) return nullptr;
  std::shared_ptr<const CompiledCode> compiled = compile(code, size, steps, plan);
  bucket.push_back(CacheEntry{std::vector<Instruction>(code, code + size), std::vector<uint32_t>(steps, steps + size),
                              std::move(plan), compiled});
  return compiled;
}

std::string native_code_status() {
  const std::optional<CompilePolicy> asked = environment_policy();
  if (asked == CompilePolicy::Off) return "off (GLINT_MACHINE_CODE=off or GLINT_KERNELS=baseline)";
  const Module& opened = module();
  if (opened.compile == nullptr) return "none: " + opened.failure;
  std::string status = opened.describe();
  if (asked == CompilePolicy::Now) status += ", at a program's first run (GLINT_MACHINE_CODE=now)";
  else status += ", once a program has run 2^20 lanes (GLINT_MACHINE_CODE=off or now to change)";
  std::lock_guard<std::mutex> lock(cache_mutex);
  if (!last_failure.empty()) status += "; a program did not compile: " + last_failure;
  return status;
}

}  // namespace glint::native
