// interp/native_code: a float run for outputs that runs compiled regions
// gives the executor's bits (a NaN's sign and payload aside), steps,
// discards and budget errors, for every
// shader case and every lecture shader, from inputs full of NaN, infinities,
// denormals and signed zeros, on every lane mask; and the cache hands each
// code its own functions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "frontend/frontend.h"
#include "interp/copy_elision.h"
#include "interp/executor.h"
#include "interp/native_code.h"
#include "runtime/pipeline/render.h"
#include "tools/scene/scene_input.h"
#include "tests/test_support.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTrivialVertex = "attribute vec4 p; void main() { gl_Position = p; }";
constexpr const char* kTrivialFragment = "precision mediump float; void main() { gl_FragColor = vec4(1.0); }";

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

ShaderSource source(const std::string& file, const std::string& text) {
  ShaderSource made;
  made.file = file;
  made.text = text;
  return made;
}

struct NamedProgram {
  std::string name;
  Program program;
};

// Every shader case that compiles, and the lecture's and the assignment's
// shaders with three.js's prelude: both stages of each.
std::vector<NamedProgram> programs_to_compare() {
  std::vector<NamedProgram> programs;
  // A shader case may be one that must fail to compile; a page's shaders must not.
  auto add = [&programs](const std::string& name, const ShaderPair& pair, bool raw) {
    MaterialOptions options;
    options.raw = raw;
    options.vertex_colors = !raw;  // the pages' vertex shaders read three.js's color attribute
    CompiledPair compiled = compile_pair(pair, options);
    if (!compiled.ok()) {
      EXPECT_TRUE(raw) << name << " does not compile:\n" << testing_support::diagnostics_text(compiled);
      return;
    }
    programs.push_back({name + " (vertex)", compiled.vertex});
    programs.push_back({name + " (fragment)", compiled.fragment});
  };
  for (const auto& entry : fs::directory_iterator(fs::path(GLINT_SOURCE_DIR) / "tests" / "shader_cases")) {
    if (entry.path().extension() != ".frag") continue;
    ShaderPair pair;
    pair.vertex = source("trivial.vert", kTrivialVertex);
    pair.fragment = source(entry.path().filename().string(), read_text(entry.path()));
    fs::path vertex = entry.path();
    vertex.replace_extension(".vert");
    if (fs::exists(vertex)) pair.vertex = source(vertex.filename().string(), read_text(vertex));
    add(entry.path().filename().string(), pair, true);
  }
  const std::string samples = std::string(GLINT_SOURCE_DIR) + "/samples/";
  const std::string reference = samples + "assignments/w06/reference.html#";
  for (const std::string& page :
       {samples + "w06_task1_gouraud.html#gouraud_phong.vert,gouraud_phong.frag",
        samples + "w06_task2_phong.html#phong.vert,phong_phong.frag", reference + "gouraud_lambert.vert,gouraud.frag",
        reference + "gouraud_blinn.vert,gouraud.frag", reference + "phong.vert,phong_lambert.frag",
        reference + "phong.vert,blinn_phong.frag", reference + "phong.vert,cook_torrance.frag",
        reference + "phong.vert,toon.frag"}) {
    add(page.substr(page.rfind('/') + 1), load_page(page), false);
  }
  return programs;
}

// Lane values a shader may meet: ordinary numbers of both signs, zeros of
// both signs, denormals, infinities, NaN, and the small ints bools and
// indices hold.
uint32_t random_bits(std::mt19937& random, ScalarKind kind) {
  if (kind != ScalarKind::Float) return static_cast<uint32_t>(static_cast<int32_t>(random() % 7) - 2);
  static const float kSpecial[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 2.0f, 1e-40f, -1e-40f, 1e30f, -1e30f};
  switch (random() % 8) {
    case 0: return 0x7fc00000u;  // NaN
    case 1: return (random() % 2) != 0 ? 0x7f800000u : 0xff800000u;
    case 2: {
      const float value = kSpecial[random() % (sizeof kSpecial / sizeof kSpecial[0])];
      uint32_t bits;
      std::memcpy(&bits, &value, sizeof bits);
      return bits;
    }
    default: {
      const float value = std::uniform_real_distribution<float>(-4.0f, 4.0f)(random);
      uint32_t bits;
      std::memcpy(&bits, &value, sizeof bits);
      return bits;
    }
  }
}

ExecutionOptions options_with(native::CompilePolicy policy, uint64_t budget) {
  ExecutionOptions options;
  options.machine_code = policy;
  options.step_budget = budget;
  return options;
}

// Runs `program` for outputs in the executor alone and with compiled
// regions, from the same registers, and compares what a run for outputs
// promises: outputs of the lanes present, discards, steps and the error.
void expect_same_runs(const NamedProgram& named, uint32_t seed) {
  const Program& program = named.program;
  const std::vector<RegisterUse> uses = register_uses(program, program.code);
  std::set<uint32_t> constants;
  for (const Constant& constant : program.constants) constants.insert(constant.reg);
  Executor alone(program), compiled(program);
  std::mt19937 random(seed);
  const LaneMask masks[] = {~LaneMask{0}, 0x0f0f'ffff'0000'fff0ull, LaneMask{1}, LaneMask{0xf} << 60,
                            (static_cast<LaneMask>(random()) << 32) | random()};
  for (LaneMask present : masks) {
    for (uint32_t reg = 0; reg < program.register_count(); ++reg) {
      if (constants.count(reg) != 0) continue;
      for (int lane = 0; lane < kBatchLanes; ++lane) {
        const uint32_t bits = random_bits(random, program.register_kinds[reg]);
        alone.lanes(reg)[lane].u = bits;
        compiled.lanes(reg)[lane].u = bits;
      }
    }
    const ExecutionError expected = alone.run_for_outputs(present, options_with(native::CompilePolicy::Off, 200000));
    const ExecutionError error = compiled.run_for_outputs(present, options_with(native::CompilePolicy::Now, 200000));
    ASSERT_EQ(error.message, expected.message) << named.name;
    ASSERT_EQ(compiled.steps(), alone.steps()) << named.name;
    ASSERT_EQ(compiled.discarded(), alone.discarded()) << named.name;
    for (uint32_t reg = 0; reg < program.register_count(); ++reg) {
      if (!uses[reg].output) continue;
      for (int lane = 0; lane < kBatchLanes; ++lane) {
        if ((present >> lane & 1) == 0) continue;
        const Scalar got = compiled.lanes(reg)[lane], want = alone.lanes(reg)[lane];
        // A NaN's sign and payload are not the shader's to see, and glint shows none:
        // LLVM, free to swap an add's operands, may pass on the other NaN of two.
        if (program.register_kinds[reg] == ScalarKind::Float && want.f != want.f) {
          ASSERT_TRUE(got.f != got.f) << named.name << ": r" << reg << " lane " << lane << " should be NaN";
          continue;
        }
        ASSERT_EQ(got.u, want.u) << named.name << ": r" << reg << " lane " << lane << " with lanes " << std::hex
                                 << present;
      }
    }
  }
}

TEST(NativeCode, TheCompilerModuleLoadsAndSaysWhatItIs) {
  const std::string status = native::native_code_status();
  EXPECT_NE(status.find("LLVM"), std::string::npos) << status;
  EXPECT_EQ(status.find("did not compile"), std::string::npos) << status;
}

TEST(NativeCode, EveryShaderRunsToTheExecutorsBits) {
  const std::vector<NamedProgram> programs = programs_to_compare();
  ASSERT_GT(programs.size(), 100u);
  size_t fragment_programs = 0, with_regions = 0;
  for (size_t i = 0; i < programs.size(); ++i) {
    const Program& program = programs[i].program;
    Executor probe(program);
    probe.run_for_outputs(LaneMask{1}, options_with(native::CompilePolicy::Now, 200000));
    if (program.stage == Stage::Fragment) {
      ++fragment_programs;
      with_regions += probe.compiled_regions() != 0;
    }
    for (uint32_t seed = 0; seed < 3; ++seed) expect_same_runs(programs[i], static_cast<uint32_t>(i * 17 + seed));
  }
  // Most fragment shaders have a region worth compiling (the trivial vertex
  // shader, moves only, has none); if none did, this test would compare nothing.
  EXPECT_GT(with_regions, fragment_programs / 2);
  EXPECT_EQ(native::native_code_status().find("did not compile"), std::string::npos) << native::native_code_status();
}

// The lecture's Phong fragment shader, compiled through the pipeline's code.
const Program& lecture_phong_fragment() {
  static const CompiledPair compiled = [] {
    MaterialOptions with_colors;
    with_colors.vertex_colors = true;
    return compile_pair(
        load_page(std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag"),
        with_colors);
  }();
  EXPECT_TRUE(compiled.ok());
  return compiled.fragment;
}

// Regions of the assignment's Toon shader, whose bands are an if-else chain
// in a function, and of Cook-Torrance, whose if holds exp and pow, which
// stay outside.
TEST(NativeCode, RegionsHoldWholeIfsAndOnlyOpsTheCompilerSpells) {
  const std::string reference = std::string(GLINT_SOURCE_DIR) + "/samples/assignments/w06/reference.html#phong.vert,";
  size_t regions_with_ifs = 0;
  for (const char* fragment : {"toon.frag", "cook_torrance.frag"}) {
    MaterialOptions with_colors;
    with_colors.vertex_colors = true;  // the assignment's vertex shader reads three.js's color attribute
    const CompiledPair compiled = compile_pair(load_page(reference + fragment), with_colors);
    ASSERT_TRUE(compiled.ok()) << fragment << "\n" << testing_support::diagnostics_text(compiled);
    const ElidedCode elided = elide_copies(compiled.fragment);
    const std::vector<native::RegionSpan> spans =
        native::find_regions(elided.code.data(), static_cast<uint32_t>(elided.code.size()));
    ASSERT_FALSE(spans.empty()) << fragment;
    uint32_t previous_end = 0;
    for (const native::RegionSpan& span : spans) {
      EXPECT_GE(span.first_pc, previous_end);
      EXPECT_LT(span.first_pc, span.end_pc);
      int depth = 0, calls = 0;
      for (uint32_t pc = span.first_pc; pc < span.end_pc; ++pc) {
        const Op op = elided.code[pc].op;
        EXPECT_TRUE(native::compiled_region_supports(op)) << fragment << ": " << op_mnemonic(op);
        if (op == Op::IfBegin) ++depth;
        if (op == Op::Else || op == Op::EndIf) {
          EXPECT_GT(depth, 0) << fragment << ": an else or endif of an outer if";
        }
        if (op == Op::EndIf) --depth;
        if (op == Op::CallBegin) ++calls;
        if (op == Op::Return) {
          EXPECT_EQ(elided.code[pc + 1].op, Op::CallEnd) << fragment << ": a return before its call's end";
        }
        if (op == Op::CallEnd) {
          EXPECT_GT(calls, 0) << fragment << ": the end of an outer call";
          --calls;
        }
      }
      EXPECT_EQ(depth, 0) << fragment << ": an if left open at pc " << span.end_pc;
      EXPECT_EQ(calls, 0) << fragment << ": a call left open at pc " << span.end_pc;
      regions_with_ifs += elided.code[span.first_pc].op == Op::IfBegin || depth != 0 ||
                          std::any_of(elided.code.begin() + span.first_pc, elided.code.begin() + span.end_pc,
                                      [](const Instruction& in) { return in.op == Op::IfBegin; });
      previous_end = span.end_pc;
    }
    // Toon's shader, its call and its band chain included, is one region.
    if (std::string(fragment) == "toon.frag") {
      ASSERT_EQ(spans.size(), 1u);
      EXPECT_EQ(spans[0].first_pc, 0u);
      EXPECT_EQ(spans[0].end_pc, elided.code.size());
    }
  }
  EXPECT_GE(regions_with_ifs, 1u);
}

TEST(NativeCode, EachCodeGetsItsOwnFunctionsAndTheSameCodeSharesThem) {
  const Program& phong = lecture_phong_fragment();
  ElidedCode elided = elide_copies(phong);
  const uint32_t size = static_cast<uint32_t>(elided.code.size());
  auto first = native::compiled_code_for(phong, elided.code.data(), size, elided.steps.data(), true);
  auto again = native::compiled_code_for(phong, elided.code.data(), size, elided.steps.data(), false);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first, again);
  // One register renamed in the middle of the code: another program, other functions.
  std::vector<Instruction> changed = elided.code;
  const std::vector<native::RegionSpan> spans = native::find_regions(changed.data(), size);
  ASSERT_FALSE(spans.empty());
  Instruction& edited = changed[spans.back().end_pc - 1];
  edited.a = edited.a == 0 ? 1 : edited.a - 1;
  EXPECT_EQ(native::compiled_code_for(phong, changed.data(), size, elided.steps.data(), false), nullptr);
  auto other = native::compiled_code_for(phong, changed.data(), size, elided.steps.data(), true);
  ASSERT_NE(other, nullptr);
  EXPECT_NE(other, first);
  // The same code with other step counts charges the budget otherwise: not shared either.
  std::vector<uint32_t> steps = elided.steps;
  steps[spans.front().first_pc] += 1;
  EXPECT_EQ(native::compiled_code_for(phong, elided.code.data(), size, steps.data(), false), nullptr);
}

// With every budget from a few steps to past the end, the compiled run
// stops where the executor's does, with its message and step count.
TEST(NativeCode, TheStepBudgetRunsOutWhereTheExecutorsDoes) {
  const Program& program = lecture_phong_fragment();
  Executor alone(program), compiled(program);
  for (uint64_t budget = 1; budget < 120; budget += 3) {
    const ExecutionError expected = alone.run_for_outputs(~LaneMask{0}, options_with(native::CompilePolicy::Off, budget));
    const ExecutionError error = compiled.run_for_outputs(~LaneMask{0}, options_with(native::CompilePolicy::Now, budget));
    EXPECT_EQ(error.message, expected.message) << budget;
    EXPECT_EQ(error.where.line, expected.where.line) << budget;
    EXPECT_EQ(compiled.steps(), alone.steps()) << budget;
  }
}

// A short run compiles nothing unless asked: the module's load is not paid.
TEST(NativeCode, AfterWarmUpCompilesOnlyOnceEnoughLanesRan) {
  const CompiledPair compiled = testing_support::compile_sources(
      "attribute vec4 p; varying vec3 v; void main() { v = p.xyz; gl_Position = p; }",
      "precision mediump float; uniform vec3 u; varying vec3 v;\n"
      "void main() { vec3 x = v * u + v; gl_FragColor = vec4(x * x - v * 0.25, 1.0); }",
      /*raw=*/true);
  ASSERT_TRUE(compiled.ok());
  const Program& program = compiled.fragment;
  const ElidedCode elided = elide_copies(program);
  const uint32_t size = static_cast<uint32_t>(elided.code.size());
  ASSERT_FALSE(native::find_regions(elided.code.data(), size).empty());
  Executor executor(program);
  const ExecutionOptions options;
  ASSERT_EQ(options.machine_code, native::CompilePolicy::AfterWarmUp);
  for (uint64_t lanes = kBatchLanes; lanes < native::kWarmUpLanes; lanes += kBatchLanes) {
    ASSERT_FALSE(executor.run_for_outputs(~LaneMask{0}, options).failed());
  }
  EXPECT_EQ(executor.compiled_regions(), 0u);
  ASSERT_FALSE(executor.run_for_outputs(~LaneMask{0}, options).failed());
  EXPECT_GT(executor.compiled_regions(), 0u);
  // Another executor of the same program finds them on its first run.
  Executor second(program);
  ASSERT_FALSE(second.run_for_outputs(LaneMask{1}, options).failed());
  EXPECT_EQ(second.compiled_regions(), executor.compiled_regions());
}

// Whole frames: the lecture scene drawn with machine code is the executor's frame, byte for byte.
TEST(NativeCode, TheLectureFrameIsTheExecutorsFrame) {
  for (const std::string& input :
       {std::string(""), std::string(GLINT_SOURCE_DIR) + "/samples/assignments/w06/reference.html#phong.vert,cook_torrance.frag",
        std::string(GLINT_SOURCE_DIR) + "/samples/scenes/shapes_blinn_phong.json"}) {
    SceneOptions scene_options;
    scene_options.input = input;
    scene_options.size = "320x240";
    scene_options.quiet = true;
    LoadedScene loaded = load_scene_input(scene_options);
    ASSERT_TRUE(loaded.ok()) << input;
    std::vector<uint8_t> images[2];
    std::vector<float> depths[2];
    for (int compiled = 0; compiled < 2; ++compiled) {
      RenderOptions options = loaded.render_options(scene_options);
      options.threads = 2;
      options.float_color = false;
      options.execution.machine_code = compiled != 0 ? native::CompilePolicy::Now : native::CompilePolicy::Off;
      Renderer renderer(options);
      const RenderResult& result = renderer.draw(loaded.scene, *loaded.camera, loaded.programs);
      ASSERT_FALSE(result.error.failed()) << result.error.message;
      images[compiled] = result.frame.color8;
      depths[compiled] = result.frame.depth;
    }
    EXPECT_EQ(images[0], images[1]) << input;
    EXPECT_EQ(depths[0], depths[1]) << input;
    size_t lit = 0;
    for (size_t i = 0; i < images[1].size(); i += 4) lit += images[1][i] != 0 || images[1][i + 1] != 0;
    EXPECT_GT(lit, 1000u) << input << ": the frame should show the scene";
  }
}

}  // namespace
}  // namespace glint
