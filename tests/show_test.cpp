// glint render --show: the frame of an expression against the same shader
// rewritten to write the expression to gl_FragColor and drawn by llvmpipe
// (OSMesa), for a vector, a scalar, a line inside a branch and a line
// inside a loop; the special colours; the statistics; bad input.
#include "tools/show/show.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "frontend/probe_rewrite.h"
#include "runtime/image.h"
#include "runtime/reference/reference_driver.h"
#include "tests/glint_process.h"
#include "tools/scene/reference_input.h"
#include "tools/show/show_maps.h"

namespace fs = std::filesystem;

namespace {

using namespace glint;
using glint::testing_support::glint_command;
using glint::testing_support::run_command;

const std::string kData = std::string(GLINT_SOURCE_DIR) + "/tests/data/show/";

SceneOptions scene_with(const std::string& fragment, const std::string& size = "160x160") {
  SceneOptions scene;
  scene.vertex_override = kData + "phong.vert";
  scene.fragment_override = kData + fragment;
  scene.size = size;
  scene.quiet = true;
  return scene;
}

// llvmpipe's frame of the scene with every fragment shader rewritten to
// store `capture` after the request's statement and write it out.
Framebuffer driver_frame(const LoadedScene& loaded, const SceneOptions& scene, const ShowRequest& request,
                         const std::string& capture) {
  std::vector<std::string> warnings;
  ReferenceInput input = make_reference_input(loaded, scene.width, scene.height, false, warnings);
  for (ReferenceMesh& mesh : input.scene.meshes) {
    const CompiledMaterial* material = nullptr;
    for (const auto& candidate : loaded.materials)
      if (&candidate->programs.fragment == mesh.fragment) material = candidate.get();
    EXPECT_NE(material, nullptr);
    mesh.fragment_source = reference_shader_text(material->prelude_fragment,
                                                 driver_probe_text(*material, request, capture), Stage::Fragment);
  }
  return make_reference_driver("llvmpipe")->draw(input.scene).frame;
}

struct Agreement {
  size_t compared = 0, within_one_level = 0;
};

// Pixels where glint shows a value and the driver drew, compared channel by channel.
Agreement compare(const ShowFrame& frame, const RgbaImage& image, const Framebuffer& driver) {
  EXPECT_EQ(image.width, driver.width);
  EXPECT_EQ(image.height, driver.height);
  const std::vector<uint8_t> theirs = driver.rgba8();
  Agreement agreement;
  for (size_t pixel = 0; pixel < frame.samples.size(); ++pixel) {
    if (frame.samples[pixel].state != ShowState::Value || !driver.covered[pixel]) continue;
    ++agreement.compared;
    bool close = true;
    for (int c = 0; c < 3; ++c) close = close && std::abs(image.pixels[pixel * 4 + c] - theirs[pixel * 4 + c]) <= 1;
    if (close) ++agreement.within_one_level;
  }
  return agreement;
}

void expect_agreement(const Agreement& agreement, size_t at_least) {
  EXPECT_GE(agreement.compared, at_least);
  // The drivers' own bar (DESIGN.md): 99.9% of pixels within a level or two.
  EXPECT_GE(agreement.within_one_level, agreement.compared * 999 / 1000)
      << agreement.within_one_level << " of " << agreement.compared << " within 1/255";
}

// The lecture's torus knot at 160x160 with one of the test's shaders.
class ShowScene : public ::testing::Test {
 protected:
  void SetUp() override { load("branch_loop.frag"); }
  void load(const std::string& fragment) {
    scene = scene_with(fragment);
    loaded = load_scene_input(scene);
    ASSERT_TRUE(loaded.ok());
  }
  // dot(N, L) at the end of main: which way the test shaders' branches go.
  ShowFrame dd() const { return draw_show_frame(loaded, scene, ShowRequest{"dd", 0}); }
  // glint's image of `frame` against llvmpipe's with `capture` stored at the request's statement.
  Agreement against_driver(const ShowFrame& frame, const ShowRequest& request, ShowRange range, Colormap colormap,
                           const std::string& capture) const {
    return compare(frame, encode_show_frame(frame, range, colormap), driver_frame(loaded, scene, request, capture));
  }

  SceneOptions scene;
  LoadedScene loaded;
};
using Show = ShowScene;
using ShowMap = ShowScene;

TEST_F(Show, VectorOverRangeEqualsTheDriversNormalMap) {
  const ShowRequest request{"N", 0};
  const ShowFrame frame = draw_show_frame(loaded, scene, request);
  EXPECT_EQ(frame.type.glsl, "vec3");
  expect_agreement(
      against_driver(frame, request, ShowRange{-1, 1}, Colormap::Viridis, "vec4((N - (-1.0)) / (1.0 - (-1.0)), 1.0)"),
      3000);
}

TEST_F(Show, ScalarThroughGrayEqualsTheDriver) {
  const ShowRequest request{"dd", 0};
  const ShowFrame frame = draw_show_frame(loaded, scene, request);
  EXPECT_EQ(frame.type.glsl, "float");
  const ShowStatistics statistics = show_statistics(frame);
  EXPECT_LT(statistics.min, 0.0);
  EXPECT_GT(statistics.max, 0.0);
  expect_agreement(against_driver(frame, request, ShowRange{-1, 1}, Colormap::Gray,
                                  "vec4(vec3((dd - (-1.0)) / (1.0 - (-1.0))), 1.0)"),
                   3000);
}

TEST_F(Show, LineInsideABranchIsGreyWhereTheBranchIsNotTaken) {
  const ShowRequest request{"shade", 15};  // shade = shade + 0.25; inside if (dd > 0.0)
  const ShowFrame frame = draw_show_frame(loaded, scene, request);
  const ShowFrame dd = this->dd();
  size_t not_reached = 0;
  for (size_t pixel = 0; pixel < frame.samples.size(); ++pixel) {
    if (dd.samples[pixel].state != ShowState::Value) continue;
    const bool taken = dd.samples[pixel].value[0] > 0.0f;
    EXPECT_EQ(frame.samples[pixel].state, taken ? ShowState::Value : ShowState::NotReached) << "pixel " << pixel;
    if (!taken) ++not_reached;
  }
  EXPECT_GT(not_reached, 100u);
  const RgbaImage image = encode_show_frame(frame, ShowRange{0, 1}, Colormap::Gray);
  for (size_t pixel = 0; pixel < frame.samples.size(); ++pixel)
    if (frame.samples[pixel].state == ShowState::NotReached) {
      EXPECT_EQ(image.pixels[pixel * 4], kNotReachedColor.r);
      break;
    }
  expect_agreement(against_driver(frame, request, ShowRange{0, 1}, Colormap::Gray, "vec4(vec3(shade), 1.0)"), 1000);
}

TEST_F(Show, ValueNotAssignedOnItsPathIsLightGreyNotALeftover) {
  // `vec3 diffuse;` is assigned only inside if (dd > 0.0); elsewhere its
  // registers hold whatever the lane's last fragment left there.
  load("unassigned.frag");
  const ShowFrame dd = this->dd();
  const ShowFrame diffuse = draw_show_frame(loaded, scene, ShowRequest{"diffuse", 0});
  const ShowFrame scaled = draw_show_frame(loaded, scene, ShowRequest{"diffuse * 0.0", 0});
  const ShowFrame picked = draw_show_frame(loaded, scene, ShowRequest{"dd > 0.0 ? diffuse.x : 0.0", 0});
  // partly.x is assigned on every path, partly.y and .z on none.
  const ShowFrame component = draw_show_frame(loaded, scene, ShowRequest{"partly.x", 0});
  const ShowFrame whole = draw_show_frame(loaded, scene, ShowRequest{"partly", 0});
  // gl_FragColor before the line that writes it.
  const ShowFrame output = draw_show_frame(loaded, scene, ShowRequest{"gl_FragColor", 10});
  size_t facing = 0, away = 0;
  for (size_t pixel = 0; pixel < dd.samples.size(); ++pixel) {
    if (dd.samples[pixel].state != ShowState::Value) continue;
    const bool lit = dd.samples[pixel].value[0] > 0.0f;
    ++(lit ? facing : away);
    EXPECT_EQ(diffuse.samples[pixel].state, lit ? ShowState::Value : ShowState::NotAssigned) << "pixel " << pixel;
    EXPECT_EQ(scaled.samples[pixel].state, lit ? ShowState::Value : ShowState::NotAssigned) << "pixel " << pixel;
    EXPECT_EQ(picked.samples[pixel].state, ShowState::Value) << "the select reads diffuse only where it is assigned";
    EXPECT_EQ(component.samples[pixel].state, ShowState::Value);
    EXPECT_EQ(whole.samples[pixel].state, ShowState::NotAssigned);
    EXPECT_EQ(output.samples[pixel].state, ShowState::NotAssigned);
  }
  EXPECT_GT(facing, 1000u);
  EXPECT_GT(away, 100u);
  // Only a value some path may leave unassigned is watched for it; dd is assigned on every path.
  EXPECT_TRUE(make_show_probe(*loaded.materials.front(), ShowRequest{"diffuse", 0}).may_read_unassigned);
  EXPECT_FALSE(make_show_probe(*loaded.materials.front(), ShowRequest{"dd", 0}).may_read_unassigned);
  EXPECT_EQ(show_statistics(diffuse).not_assigned, away);
  EXPECT_EQ(show_statistics(diffuse).fragments, facing);
  const RgbaImage image = encode_show_frame(diffuse, ShowRange{0, 1}, Colormap::Gray);
  for (size_t pixel = 0; pixel < diffuse.samples.size(); ++pixel)
    if (diffuse.samples[pixel].state == ShowState::NotAssigned) {
      EXPECT_EQ(image.pixels[pixel * 4], kNotAssignedColor.r);
      EXPECT_EQ(image.pixels[pixel * 4 + 2], kNotAssignedColor.b);
    }
  const ShowResult result = run_show(loaded, scene, [] {
    ShowOptions options;
    options.expressions = {"diffuse"};
    return options;
  }());
  EXPECT_NE(show_summary(result).find(std::to_string(away) + " read a variable not assigned on their path"),
            std::string::npos)
      << show_summary(result);
  EXPECT_EQ(show_json(result)["panels"][0]["not_assigned"], away);
}

TEST_F(Show, LineInsideALoopKeepsTheLastExecution) {
  const ShowRequest request{"sum", 20};  // sum += ...; four times
  const ShowFrame frame = draw_show_frame(loaded, scene, request);
  size_t values = 0;
  for (const ShowSample& sample : frame.samples)
    if (sample.state == ShowState::Value) {
      EXPECT_EQ(sample.executions, 4u);
      ++values;
    }
  EXPECT_GT(values, 3000u);
  expect_agreement(
      against_driver(frame, request, ShowRange{0, 8}, Colormap::Gray, "vec4(vec3((sum - 0.0) / (8.0 - 0.0)), 1.0)"),
      3000);
}

TEST_F(Show, NanAndInfinityHaveTheirColoursAndAreCounted) {
  // log of a negative is NaN; 1/0 is +Inf and -1/0 is -Inf where shade is 0.
  const ShowFrame nan_frame = draw_show_frame(loaded, scene, ShowRequest{"log(dd)", 0});
  const ShowFrame inf_frame = draw_show_frame(loaded, scene, ShowRequest{"(dd > 0.0 ? 1.0 : -1.0) / shade", 0});
  const ShowFrame dd = this->dd();
  const RgbaImage nan_image = encode_show_frame(nan_frame, ShowRange{-1, 1}, Colormap::Viridis);
  const RgbaImage inf_image = encode_show_frame(inf_frame, ShowRange{-1, 1}, Colormap::Viridis);
  size_t negative = 0;
  for (size_t pixel = 0; pixel < dd.samples.size(); ++pixel) {
    if (dd.samples[pixel].state != ShowState::Value || !(dd.samples[pixel].value[0] < 0.0f)) continue;
    ++negative;
    EXPECT_TRUE(std::isnan(nan_frame.samples[pixel].value[0]));
    EXPECT_EQ(nan_image.pixels[pixel * 4 + 0], kNanColor.r);
    EXPECT_EQ(nan_image.pixels[pixel * 4 + 1], kNanColor.g);
    EXPECT_EQ(inf_image.pixels[pixel * 4 + 0], kNegativeInfinityColor.r);
    EXPECT_EQ(inf_image.pixels[pixel * 4 + 2], kNegativeInfinityColor.b);
  }
  EXPECT_GT(negative, 100u);
  EXPECT_EQ(show_statistics(nan_frame).nan, negative);
  EXPECT_EQ(show_statistics(inf_frame).negative_infinity, negative);
}

TEST_F(Show, DiscardedFragmentsHaveTheirOwnColour) {
  load("discard.frag");
  const ShowFrame frame = draw_show_frame(loaded, scene, ShowRequest{"dd", 0});
  const ShowStatistics statistics = show_statistics(frame);
  EXPECT_GT(statistics.discarded, 100u);
  EXPECT_GE(statistics.min, 0.0) << "no fragment with dd < 0 gets past the discard";
  const RgbaImage image = encode_show_frame(frame, frame_range(statistics), Colormap::Viridis);
  for (size_t pixel = 0; pixel < frame.samples.size(); ++pixel)
    if (frame.samples[pixel].state == ShowState::Discarded) {
      EXPECT_EQ(image.pixels[pixel * 4 + 1], kDiscardedColor.g);
    }
}

TEST_F(Show, VertexStageValueIsInterpolatedAsAVarying) {
  // normal_vector is written at the vertex shader's line 9 and read as a
  // varying by the fragment shader: the vertex-stage value at that line,
  // interpolated, is the fragment shader's input.
  const ShowFrame vertex = draw_show_frame(loaded, scene, ShowRequest{"normalMatrix * normal", 9, Stage::Vertex});
  const ShowFrame fragment = draw_show_frame(loaded, scene, ShowRequest{"normal_vector", 0});
  EXPECT_EQ(vertex.type.glsl, "vec3");
  size_t compared = 0;
  for (size_t pixel = 0; pixel < fragment.samples.size(); ++pixel) {
    if (fragment.samples[pixel].state != ShowState::Value) continue;
    ASSERT_EQ(vertex.samples[pixel].state, ShowState::Value) << "pixel " << pixel;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(vertex.samples[pixel].value[c], fragment.samples[pixel].value[c], 1e-5) << "pixel " << pixel;
    ++compared;
  }
  EXPECT_GT(compared, 3000u);
  EXPECT_TRUE(vertex.notes.empty()) << "normalMatrix * normal is assigned on every path";
  // A vertex value some path leaves unassigned: glint says it cannot vouch for it.
  SceneOptions tinted = scene;
  tinted.vertex_override = kData + "tint.vert";
  const LoadedScene tinted_scene = load_scene_input(tinted);
  ASSERT_TRUE(tinted_scene.ok());
  const ShowFrame tint = draw_show_frame(tinted_scene, tinted, ShowRequest{"tint", 13, Stage::Vertex});
  ASSERT_EQ(tint.notes.size(), 1u);
  EXPECT_NE(tint.notes[0].find("never assigned"), std::string::npos) << tint.notes[0];
  // A vertex-stage expression over a fragment-only name is the expression's error, at the vertex line.
  try {
    draw_show_frame(loaded, scene, ShowRequest{"gl_FragCoord", 9, Stage::Vertex});
    ADD_FAILURE() << "gl_FragCoord is no vertex-stage name";
  } catch (const ShowExpressionError& error) {
    EXPECT_NE(std::string(error.what()).find("phong.vert:9"), std::string::npos) << error.what();
  }
}

TEST(ShowProbeRewrite, EndOfMainAndKeptDiscard) {
  const std::string text = "void main() {\n  float a = 1.0;\n  if (a > 0.0) discard;\n  a = 2.0;\n}\n";
  ProbePoint point;
  point.capture = "vec4(a)";
  point.at_end_of_main = true;
  point.keep_discard = true;
  const std::string rewritten = rewrite_for_probe(text, point);
  EXPECT_NE(rewritten.find("a = 2.0;\n glint_probe_value = vec4(a); }"), std::string::npos) << rewritten;
  EXPECT_NE(rewritten.find("discard;"), std::string::npos) << rewritten;
  point.keep_discard = false;
  EXPECT_EQ(rewrite_for_probe(text, point).find("discard"), std::string::npos);
  point.line = 2;
  EXPECT_THROW(rewrite_for_probe(text, point), ProbeRewriteError) << "the end of main names no line";
}

// ---- Maps ---------------------------------------------------------------

TEST_F(ShowMap, HitsCountTheRunsOfALineInsideALoopAndBranch) {
  const ShowMapImage loop = draw_show_map(loaded, scene, parse_show_map("hits:20"));
  EXPECT_GT(loop.statistics.fragments, 3000u);
  EXPECT_EQ(loop.statistics.min, 4.0);
  EXPECT_EQ(loop.statistics.max, 4.0);
  const ShowMapImage branch = draw_show_map(loaded, scene, parse_show_map("hits:15"));
  EXPECT_GT(branch.statistics.not_reached, 100u);
  EXPECT_EQ(branch.statistics.fragments + branch.statistics.not_reached, loop.statistics.fragments);
}

TEST_F(ShowMap, BranchSaysWhichWayTheIfWentAsTheConditionDoes) {
  const ShowFrame branch = draw_branch_frame(loaded, scene, 12);  // if ( dd > 0.0 )
  const ShowFrame dd = this->dd();
  const ShowMapImage map = draw_show_map(loaded, scene, parse_show_map("branch:12"));
  size_t taken = 0, skipped = 0;
  for (size_t pixel = 0; pixel < dd.samples.size(); ++pixel) {
    if (dd.samples[pixel].state != ShowState::Value) continue;
    ASSERT_EQ(branch.samples[pixel].state, ShowState::Value);
    const bool expected = dd.samples[pixel].value[0] > 0.0f;
    EXPECT_EQ(branch.samples[pixel].value[0], expected ? 1.0f : 0.0f);
    EXPECT_EQ(branch.samples[pixel].value[1], expected ? 0.0f : 1.0f);
    const Color colour = expected ? kBranchThenColor : kBranchElseColor;
    EXPECT_EQ(map.image.pixels[pixel * 4 + 1], colour.g);
    ++(expected ? taken : skipped);
  }
  EXPECT_GT(taken, 100u);
  EXPECT_GT(skipped, 100u);
  EXPECT_THROW(draw_show_map(loaded, scene, parse_show_map("branch:15")), ShowExpressionError) << "no if there";
}

TEST_F(ShowMap, CostCountsMoreStepsWhereTheBranchRuns) {
  const ShowFrame cost = draw_watched_frame(loaded, scene, ShowWatch{true, false});
  const ShowFrame dd = this->dd();
  uint64_t taken = 0, skipped = 0;
  for (size_t pixel = 0; pixel < dd.samples.size(); ++pixel) {
    if (dd.samples[pixel].state != ShowState::Value) continue;
    EXPECT_GT(cost.samples[pixel].steps, 10u);
    uint64_t& steps = dd.samples[pixel].value[0] > 0.0f ? taken : skipped;
    if (steps == 0) steps = cost.samples[pixel].steps;
  }
  EXPECT_GT(taken, skipped) << "the taken branch runs two more statements";
  EXPECT_GT(draw_show_map(loaded, scene, parse_show_map("cost")).statistics.max, 10.0);
}

TEST_F(ShowMap, UbFindsTheOpThatFirstMadeANan) {
  load("nan.frag");
  const ShowFrame frame = draw_watched_frame(loaded, scene, ShowWatch{false, true});
  const ShowFrame dd = this->dd();
  size_t negative = 0;
  for (size_t pixel = 0; pixel < dd.samples.size(); ++pixel) {
    if (dd.samples[pixel].state != ShowState::Value) continue;
    const bool bad = dd.samples[pixel].value[0] < 0.0f;
    EXPECT_EQ(frame.samples[pixel].non_finite, bad ? NonFinite::Nan : NonFinite::None);
    if (bad) {
      EXPECT_STREQ(op_mnemonic(frame.samples[pixel].non_finite_op), "sqrt");
      ++negative;
    }
  }
  EXPECT_GT(negative, 100u);
  const ShowMapImage map = draw_show_map(loaded, scene, parse_show_map("ub"));
  EXPECT_EQ(map.statistics.nan, negative);
  ASSERT_GE(map.legend.swatches.size(), 2u);
  // The sqrt of a negative is undefined behaviour before it is a NaN: the map names the cause, at its line.
  EXPECT_EQ(map.legend.swatches[1].second, "sqrt-domain at line 10 " + std::to_string(negative));
}

TEST_F(ShowMap, UbColoursFiniteUndefinedBehaviourByCauseAndLine) {
  // clamp(0.5, dd, 0.25) has min > max where dd > 0.25 (line 11); the loop
  // reads weights[3] of a float[3] where dd < -0.5 (line 18). Both stay finite.
  load("ub.frag");
  const ShowFrame frame = draw_watched_frame(loaded, scene, ShowWatch{false, true, false});
  const ShowFrame dd = this->dd();
  size_t clamped = 0, indexed = 0, clean = 0;
  for (size_t pixel = 0; pixel < dd.samples.size(); ++pixel) {
    if (dd.samples[pixel].state != ShowState::Value) continue;
    const float value = dd.samples[pixel].value[0];
    const ShowSample& hit = frame.samples[pixel];
    EXPECT_EQ(frame.samples[pixel].non_finite, NonFinite::None);
    if (value > 0.25f) {
      ASSERT_TRUE(hit.hit) << "pixel " << pixel;
      EXPECT_EQ(hit.hit_kind, CheckKind::ClampBounds);
      EXPECT_EQ(hit.hit_line, 11u);
      ++clamped;
    } else if (value < -0.5f) {
      ASSERT_TRUE(hit.hit) << "pixel " << pixel;
      EXPECT_EQ(hit.hit_kind, CheckKind::IndexOutOfRange);
      EXPECT_EQ(hit.hit_line, 18u);
      ++indexed;
    } else {
      EXPECT_FALSE(hit.hit) << "pixel " << pixel << " dd " << value;
      ++clean;
    }
  }
  EXPECT_GT(clamped, 100u);
  EXPECT_GT(indexed, 10u);
  EXPECT_GT(clean, 100u);
  const ShowMapImage map = draw_show_map(loaded, scene, parse_show_map("ub"));
  std::vector<std::string> names;
  for (const auto& swatch : map.legend.swatches) names.push_back(swatch.second);
  EXPECT_NE(std::find(names.begin(), names.end(), "clamp-bounds at line 11 " + std::to_string(clamped)), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "index-out-of-range at line 18 " + std::to_string(indexed)),
            names.end());
  // The legend is as wide as its longest name.
  EXPECT_GE(map.image.width, frame.width);
  const RgbaImage drawn = with_legend(map.image, map.legend);
  EXPECT_GE(drawn.width - map.image.width,
            Canvas::text_width("index-out-of-range at line 18 " + std::to_string(indexed)) + 20);
}

TEST_F(ShowMap, OverdrawCountsFragmentsPerPixel) {
  const ShowMapImage map = draw_show_map(loaded, scene, parse_show_map("overdraw"));
  // The knot crosses itself: some pixels are shaded twice or more, none
  // fewer than once where anything is drawn.
  EXPECT_EQ(map.statistics.min, 1.0);
  EXPECT_GE(map.statistics.max, 2.0);
  EXPECT_THROW(parse_show_map("overdraw:3"), UsageError);
  EXPECT_THROW(parse_show_map("hits"), UsageError);
  EXPECT_THROW(parse_show_map("heat"), UsageError);
}

// ---- The command --------------------------------------------------------

std::string scene_arguments() {
  return "--vertex " + kData + "phong.vert --fragment " + kData + "branch_loop.frag --size 64x64";
}

TEST(ShowCommand, WritesTheImageWithItsLegendAndPrintsStatistics) {
  const fs::path output = fs::temp_directory_path() / ("glint_show_" + std::to_string(getpid()) + ".png");
  const auto run =
      run_command(glint_command("render -q " + scene_arguments() + " --show dd --json -o " + output.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json json = nlohmann::json::parse(run.output);
  const nlohmann::json& panel = json["panels"][0];
  EXPECT_EQ(panel["type"], "float");
  EXPECT_GT(panel["fragments"].get<int>(), 100);
  EXPECT_LT(panel["min"].get<double>(), panel["mean"].get<double>());
  EXPECT_LT(panel["mean"].get<double>(), panel["max"].get<double>());
  EXPECT_EQ(panel["nan"], 0);
  int width = 0, height = 0;
  read_png(output.string(), width, height);
  EXPECT_GT(width, 64) << "the legend sits beside the image";
  EXPECT_EQ(
      run_command(glint_command("render -q " + scene_arguments() + " --show dd --no-legend -o " + output.string()))
          .exit_code,
      0);
  read_png(output.string(), width, height);
  EXPECT_EQ(width, 64);
  EXPECT_EQ(height, 64);
  fs::remove(output);
}

TEST(ShowCommand, BadExpressionOrLineNamesTheStudentsLineAndExitsOne) {
  const fs::path output = fs::temp_directory_path() / ("glint_show_bad_" + std::to_string(getpid()) + ".png");
  const std::string base = "render -q " + scene_arguments() + " -o " + output.string();
  const auto unknown = run_command(glint_command(base + " --show nosuch --at 15 2>&1"));
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("branch_loop.frag:15"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("nosuch"), std::string::npos) << unknown.output;
  const auto blank = run_command(glint_command(base + " --show dd --at 5 2>&1"));
  EXPECT_EQ(blank.exit_code, 1);
  EXPECT_NE(blank.output.find("branch_loop.frag:5"), std::string::npos) << blank.output;
  const auto header = run_command(glint_command(base + " --show sum --at 18 2>&1"));
  EXPECT_EQ(header.exit_code, 1) << header.output;
  // A page's script block: the student's lines are the page's, not the block's.
  const std::string phong = std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag";
  const auto page =
      run_command(glint_command("render -q " + phong + " --show C --at 61 -o " + output.string() + " 2>&1"));
  EXPECT_EQ(page.exit_code, 1);
  EXPECT_NE(page.output.find("w06_task2_phong.html:61: the statement at line 61 is not a simple statement"),
            std::string::npos)
      << page.output;
  // On `if (dd <= 0.0) { ds = 0.0; }` the value is taken after the statement inside the braces.
  const auto inside =
      run_command(glint_command("render -q " + phong + " --show ds --at 70 --json -o " + output.string()));
  EXPECT_EQ(inside.exit_code, 0) << inside.output;
  fs::remove(output);
  const auto matrix = run_command(glint_command(base + " --show 'mat3(dd)' 2>&1"));
  EXPECT_EQ(matrix.exit_code, 1);
  EXPECT_NE(matrix.output.find("not a float, int, bool or vector"), std::string::npos) << matrix.output;
  const auto alone = run_command(glint_command(base + " --at 15 2>&1"));
  EXPECT_EQ(alone.exit_code, 2) << "--at without --show draws nothing of its own";
  EXPECT_NE(alone.output.find("go with --show"), std::string::npos) << alone.output;
  const auto range = run_command(glint_command(base + " --show dd --range 1,0 2>&1"));
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_NE(range.output.find("--range"), std::string::npos) << range.output;
  EXPECT_FALSE(fs::exists(output)) << "nothing is written for bad input";
}

TEST(ShowCommand, AShaderOnOneLineIsShownAndItsErrorsPointAtTheStudentsColumn) {
  const fs::path output = fs::temp_directory_path() / ("glint_show_line_" + std::to_string(getpid()) + ".png");
  const std::string scene = "render -q --vertex " + kData + "phong.vert --fragment " + kData +
                            "one_line.frag --size 48x48 -o " + output.string();
  // The line's first statement is a declaration the probe cannot follow; N is in scope after the third.
  const auto shown = run_command(glint_command(scene + " --show N --at 2 --json"));
  EXPECT_EQ(shown.exit_code, 0) << shown.output;
  EXPECT_NE(shown.output.find("\"type\": \"vec3\""), std::string::npos) << shown.output;
  // The loop runs past a small budget: the plain draw and the probed one name the same column.
  const auto plain = run_command(glint_command(scene + " --step-budget 1000 2>&1"));
  const auto probed = run_command(glint_command(scene + " --step-budget 1000 --show N 2>&1"));
  const std::string at = "one_line.frag:2:";
  const size_t plain_at = plain.output.find(at), probed_at = probed.output.find(at);
  ASSERT_NE(plain_at, std::string::npos) << plain.output;
  ASSERT_NE(probed_at, std::string::npos) << probed.output;
  const std::string column = plain.output.substr(plain_at + at.size(), plain.output.find(':', plain_at + at.size()) -
                                                                           plain_at - at.size());
  EXPECT_EQ(column, "93") << "the for loop's column in the student's text";
  EXPECT_EQ(probed.output.substr(probed_at + at.size(), column.size() + 1), column + ":") << probed.output;
  fs::remove(output);
}

}  // namespace
