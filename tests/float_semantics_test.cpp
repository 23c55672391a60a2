// NaN, infinities, signed zeros and denormals as the real drivers compute
// them: every built-in and operator runs on a grid of operand classes through
// llvmpipe (this process) and softpipe (a child process, since Mesa loads
// one Gallium driver per process), both drawing into a float colour target,
// and through glint's interpreter, in the fragment and the vertex stage.
// glint must give llvmpipe's bits (any NaN matching any NaN) wherever an
// operand is special, and within a few ulp where llvmpipe approximates;
// where softpipe departs from llvmpipe is recorded. The tables of results
// are written to build/float_semantics.md (one special operand at a time),
// build/float_semantics_full.md (the whole grid) and
// build/float_semantics_colour_write.md (what a UNORM8 buffer stores).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "frontend/frontend.h"
#include "interp/executor.h"
#include "interp/float_kernels.h"
#include "runtime/pipeline/render.h"
#include "runtime/reference/probe_draw.h"
#include "runtime/reference/reference_driver.h"
#include "runtime/framebuffer.h"
#include "runtime/threejs/uniforms.h"
#include "tests/glint_process.h"

namespace glint {
namespace {

// The operand classes, in the order the shader's operand() produces them.
const char* const kClassNames[] = {"NaN", "+Inf", "-Inf", "+0",  "-0",  "1e-40", "0.5",
                                   "-1.5", "2",    "1",    "0.1", "3.7", "-100"};
constexpr int kClasses = 13;

struct BuiltinCase {
  const char* name;
  int operands;            // how many of x, y, z the expression reads
  const char* expression;  // GLSL, a float
  int base[3];             // the ordinary classes the table holds the other operands at
  // On ordinary operands (no NaN, infinity, zero or denormal), how many
  // units in the last place glint may be from llvmpipe: 0 where both round
  // the same operations; more where llvmpipe approximates (exp2, log2 and
  // the functions built on them) or contracts a * b + c into one fused
  // multiply-add, which glint never does.
  int ordinary_ulps = 0;
};

// Every §8 built-in on floats, the operators, the conversions, and a few
// vector forms whose zero-length and NaN cases matter (normalize, length).
const BuiltinCase kCases[] = {
    {"-x", 1, "-x", {6, 6, 6}},
    {"x + y", 2, "x + y", {6, 8, 6}},
    {"x - y", 2, "x - y", {6, 8, 6}},
    {"x * y", 2, "x * y", {6, 8, 6}},
    {"x / y", 2, "x / y", {6, 8, 6}},
    {"radians", 1, "radians(x)", {6, 6, 6}},
    {"degrees", 1, "degrees(x)", {6, 6, 6}},
    {"sin", 1, "sin(x)", {6, 6, 6}, 2},
    {"cos", 1, "cos(x)", {6, 6, 6}, 2},
    {"tan", 1, "tan(x)", {6, 6, 6}, 2},
    {"asin", 1, "asin(x)", {6, 6, 6}},
    {"acos", 1, "acos(x)", {6, 6, 6}},
    {"atan", 1, "atan(x)", {6, 6, 6}},
    {"atan2", 2, "atan(x, y)", {6, 8, 6}},
    {"pow", 2, "pow(x, y)", {8, 6, 6}, 4},
    {"exp", 1, "exp(x)", {6, 6, 6}, 4},
    {"log", 1, "log(x)", {6, 6, 6}, 4},
    {"exp2", 1, "exp2(x)", {6, 6, 6}, 4},
    {"log2", 1, "log2(x)", {6, 6, 6}, 4},
    {"sqrt", 1, "sqrt(x)", {6, 6, 6}},
    {"inversesqrt", 1, "inversesqrt(x)", {6, 6, 6}},
    {"abs", 1, "abs(x)", {6, 6, 6}},
    {"sign", 1, "sign(x)", {6, 6, 6}},
    {"floor", 1, "floor(x)", {6, 6, 6}},
    {"ceil", 1, "ceil(x)", {6, 6, 6}},
    {"fract", 1, "fract(x)", {6, 6, 6}},
    {"mod", 2, "mod(x, y)", {8, 6, 6}},
    {"min", 2, "min(x, y)", {6, 8, 6}},
    {"max", 2, "max(x, y)", {6, 8, 6}},
    {"clamp", 3, "clamp(x, y, z)", {6, 7, 8}},
    {"mix", 3, "mix(x, y, z)", {7, 8, 6}},
    {"step", 2, "step(x, y)", {6, 8, 6}},
    {"smoothstep", 3, "smoothstep(x, y, z)", {7, 8, 6}},
    {"x < y", 2, "float(x < y)", {6, 8, 6}},
    {"x <= y", 2, "float(x <= y)", {6, 8, 6}},
    {"x > y", 2, "float(x > y)", {6, 8, 6}},
    {"x >= y", 2, "float(x >= y)", {6, 8, 6}},
    {"x == y", 2, "float(x == y)", {6, 8, 6}},
    {"x != y", 2, "float(x != y)", {6, 8, 6}},
    {"int(x)", 1, "float(int(x) / 2)", {6, 6, 6}},
    {"int(x * 1e10)", 1, "float(int(x * 1e10) / 2)", {6, 6, 6}},
    {"bool(x)", 1, "float(bool(x))", {6, 6, 6}},
    {"length", 1, "length(x)", {6, 6, 6}},
    {"length(vec2)", 2, "length(vec2(x, y))", {6, 8, 6}, 2},
    {"distance", 2, "distance(x, y)", {6, 8, 6}},
    {"dot", 2, "dot(x, y)", {6, 8, 6}},
    {"dot(vec2)", 2, "dot(vec2(x, y), vec2(y, x))", {6, 8, 6}, 2},
    {"normalize", 1, "normalize(x)", {6, 6, 6}},
    {"normalize(vec3).x", 3, "normalize(vec3(x, y, z)).x", {6, 8, 7}, 2},
    {"cross.x", 3, "cross(vec3(x, y, z), vec3(z, x, y)).x", {6, 8, 7}, 2},
    {"faceforward", 3, "faceforward(x, y, z)", {6, 8, 7}},
    {"reflect", 2, "reflect(x, y)", {6, 8, 6}},
    {"refract", 3, "refract(x, y, z)", {6, 8, 7}},
};
constexpr int kCaseCount = static_cast<int>(std::size(kCases));
constexpr int kGridPoints = kClasses * kClasses * kClasses;
// The classes that are not ordinary numbers: NaN, both infinities, both zeros, the denormal.
constexpr int kSpecialClasses = 6;

// The operand uniforms and operand(), which turns a class index into its
// value at run time: NaN and the infinities are divided out of uniforms, so
// that no compiler can fold them.
const char* const kOperands =
    "uniform float zero;\n"
    "uniform float one;\n"
    "uniform float tiny;\n"
    "uniform float ordinary[7];\n"
    "float operand(float index) {\n"
    "  if (index < 0.5) return zero / zero;\n"
    "  if (index < 1.5) return one / zero;\n"
    "  if (index < 2.5) return -one / zero;\n"
    "  if (index < 3.5) return zero;\n"
    "  if (index < 4.5) return -zero;\n"
    "  if (index < 5.5) return tiny;\n"
    "  float value = ordinary[0];\n"
    "  for (int i = 1; i < 7; i++) {\n"
    "    if (index > 5.5 + float(i)) value = ordinary[i];\n"
    "  }\n"
    "  return value;\n"
    "}\n";
const double kOrdinaryValues[] = {0.5, -1.5, 2.0, 1.0, 0.1, 3.7, -100.0};

// Fragment stage: pixel column x + 13 y, row z (GL's y, from the bottom)
// picks the operands; the result goes to a float colour target.
std::string fragment_measure_source(const std::string& expression) {
  return std::string("precision highp float;\n") + kOperands +
         "void main() {\n"
         "  float column = floor(gl_FragCoord.x);\n"
         "  float x = operand(column - 13.0 * floor(column / 13.0));\n"
         "  float y = operand(floor(column / 13.0));\n"
         "  float z = operand(floor(gl_FragCoord.y));\n"
         "  gl_FragColor = vec4(" +
         expression + ", 0.0, 0.0, 1.0);\n}\n";
}

const char* const kQuadVertexSource =
    "attribute vec3 position;\n"
    "void main() { gl_Position = vec4(position, 1.0); }\n";

// Vertex stage: each vertex's position holds its three class indices; the
// result is a varying that transform feedback captures.
std::string vertex_measure_source(const std::string& expression) {
  return std::string("precision highp float;\nattribute vec3 position;\nvarying float result;\n") + kOperands +
         "void main() {\n"
         "  float x = operand(position.x);\n"
         "  float y = operand(position.y);\n"
         "  float z = operand(position.z);\n"
         "  result = " +
         expression + ";\n  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);\n}\n";
}

const char* const kVaryingFragmentSource =
    "precision highp float;\nvarying float result;\nvoid main() { gl_FragColor = vec4(result); }\n";

enum class MeasuredStage { Fragment, Vertex };

// One mesh with the operand uniforms, compiled by glint for both sides: the
// reference drivers take its programs' uniforms and varyings from them.
struct MeasureScene {
  MeasureScene(MeasuredStage stage, const std::string& vertex, const std::string& fragment, int width, int height)
      : width(width), height(height) {
    camera.perspective = false;
    auto geometry = std::make_shared<Geometry>();
    geometry->type = "BufferGeometry";
    VertexAttribute position;
    position.name = "position";
    position.item_size = 3;
    if (stage == MeasuredStage::Fragment) {
      position.data = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
      geometry->index = {0, 1, 2, 0, 2, 3};
    } else {
      // Every grid point once, padded to whole (degenerate) triangles.
      for (int point = 0; point < kGridPoints + 2; ++point) {
        const int k = point % kGridPoints;
        position.data.insert(position.data.end(), {static_cast<float>(k % kClasses),
                                                   static_cast<float>(k / kClasses % kClasses),
                                                   static_cast<float>(k / kClasses / kClasses)});
      }
    }
    geometry->vertex_count = static_cast<uint32_t>(position.data.size() / 3);
    geometry->attributes.push_back(position);
    auto material = std::make_shared<Material>();
    material->type = "RawShaderMaterial";
    material->raw = true;
    material->vertex_shader = vertex;
    material->fragment_shader = fragment;
    material->uniforms = {{"zero", {{"value", 0.0}}},
                          {"one", {{"value", 1.0}}},
                          {"tiny", {{"value", 1e-40}}},
                          {"ordinary",
                           {{"value", std::vector<double>(std::begin(kOrdinaryValues), std::end(kOrdinaryValues))}}}};
    scene.geometries.push_back(geometry);
    scene.materials.push_back(material);
    Mesh mesh;
    mesh.geometry = geometry;
    mesh.material = material;
    scene.meshes.push_back(mesh);

    ShaderPair pair;
    pair.vertex.file = "measure.vert";
    pair.vertex.text = vertex;
    pair.fragment.file = "measure.frag";
    pair.fragment.text = fragment;
    MaterialOptions options;
    options.raw = true;
    compiled = compile_pair(pair, options);
  }

  ReferenceScene reference(bool capture) const {
    ReferenceScene reference;
    reference.scene = &scene;
    reference.camera = &camera;
    reference.width = width;
    reference.height = height;
    reference.capture_vertex_outputs = capture;
    reference.meshes.push_back({&scene.meshes[0], scene.materials[0]->vertex_shader,
                                scene.materials[0]->fragment_shader, &compiled.vertex, &compiled.fragment});
    return reference;
  }

  // Loads the uniforms as the draw would into an executor of one of the programs.
  void load_uniforms(Executor& executor) const {
    std::vector<std::string> warnings;
    for (const UniformAssignment& uniform : resolve_uniforms(executor.program(), *scene.materials[0],
                                                             mesh_transforms(scene.meshes[0], camera), warnings))
      executor.broadcast(uniform.reg, uniform.value);
  }

  int width, height;
  Scene scene;
  Camera camera;
  CompiledPair compiled;
};

MeasureScene fragment_scene(const BuiltinCase& builtin) {
  return MeasureScene(MeasuredStage::Fragment, kQuadVertexSource, fragment_measure_source(builtin.expression),
                      kClasses * kClasses, kClasses);
}
MeasureScene vertex_scene(const BuiltinCase& builtin) {
  return MeasureScene(MeasuredStage::Vertex, vertex_measure_source(builtin.expression), kVaryingFragmentSource, 4,
                      4);
}

// One case's results at every grid point x + 13 y + 169 z, as raw bits.
using Results = std::vector<uint32_t>;

// Results of both stages for every case, as one driver (or glint) computes them.
struct Measurement {
  std::vector<Results> fragment, vertex;
};

Results fragment_results_of(FloatReferenceDriver& driver, const BuiltinCase& builtin) {
  const MeasureScene measure = fragment_scene(builtin);
  EXPECT_TRUE(measure.compiled.ok()) << builtin.name;
  const ReferenceFloatFrame frame = driver.draw(measure.reference(false));
  Results results(kGridPoints);
  for (int z = 0; z < kClasses; ++z)
    for (int column = 0; column < kClasses * kClasses; ++column)
      results[column + kClasses * kClasses * z] =
          std::bit_cast<uint32_t>(frame.pixel(column, kClasses - 1 - z)[0]);
  return results;
}

Results vertex_results_of(ReferenceDriver& driver, const BuiltinCase& builtin) {
  const MeasureScene measure = vertex_scene(builtin);
  EXPECT_TRUE(measure.compiled.ok()) << builtin.name;
  const ReferenceFrame frame = driver.draw(measure.reference(true));
  Results results(kGridPoints, std::bit_cast<uint32_t>(std::numeric_limits<float>::quiet_NaN()));
  if (frame.vertex_outputs.empty()) {
    ADD_FAILURE() << builtin.name << ": no vertex outputs captured";
    return results;
  }
  const VertexOutputTable& outputs = frame.vertex_outputs[0];
  const int offset = outputs.offset_of("result");
  EXPECT_GE(offset, 0) << builtin.name;
  if (offset < 0) return results;
  for (int point = 0; point < kGridPoints; ++point)
    results[point] = std::bit_cast<uint32_t>(outputs.vertex(static_cast<uint32_t>(point))[offset]);
  return results;
}

Measurement driver_measurement(const std::string& driver_name) {
  std::unique_ptr<FloatReferenceDriver> float_driver = make_float_reference_driver(driver_name);
  std::unique_ptr<ReferenceDriver> driver = make_reference_driver(driver_name);
  Measurement measurement;
  for (const BuiltinCase& builtin : kCases) {
    measurement.fragment.push_back(fragment_results_of(*float_driver, builtin));
    measurement.vertex.push_back(vertex_results_of(*driver, builtin));
  }
  return measurement;
}

// glint's interpreter on the same programs, lanes set as the draw would set them.
Results glint_results(const Program& program, const MeasureScene& measure, MeasuredStage stage, FloatModel model) {
  Executor executor(program);
  measure.load_uniforms(executor);
  ExecutionOptions options;
  options.float_model = model;
  const Variable* position = program.find_attribute("position");
  const Variable* result = program.find_varying("result");
  Results results(kGridPoints);
  for (int first = 0; first < kGridPoints; first += kBatchLanes) {
    for (int lane = 0; lane < kBatchLanes; ++lane) {
      const int point = std::min(first + lane, kGridPoints - 1);
      const float classes[3] = {static_cast<float>(point % kClasses), static_cast<float>(point / kClasses % kClasses),
                                static_cast<float>(point / kClasses / kClasses)};
      if (stage == MeasuredStage::Vertex) {
        for (int c = 0; c < 3; ++c) executor.lanes(position->first_register + c)[lane].f = classes[c];
      } else {
        const float coordinates[4] = {classes[0] + kClasses * classes[1] + 0.5f, classes[2] + 0.5f, 0.5f, 1.0f};
        for (int c = 0; c < 4; ++c) executor.lanes(program.builtins.frag_coord + c)[lane].f = coordinates[c];
      }
    }
    EXPECT_FALSE(executor.run(~LaneMask{0}, options).failed());
    const uint32_t output = stage == MeasuredStage::Vertex ? result->first_register : program.builtins.frag_color;
    for (int lane = 0; lane < kBatchLanes && first + lane < kGridPoints; ++lane)
      results[first + lane] = executor.lanes(output)[lane].u;
  }
  return results;
}

Measurement glint_measurement(FloatModel model) {
  Measurement measurement;
  for (const BuiltinCase& builtin : kCases) {
    const MeasureScene fragment = fragment_scene(builtin);
    const MeasureScene vertex = vertex_scene(builtin);
    EXPECT_TRUE(fragment.compiled.ok() && vertex.compiled.ok()) << builtin.name;
    measurement.fragment.push_back(glint_results(fragment.compiled.fragment, fragment, MeasuredStage::Fragment, model));
    measurement.vertex.push_back(glint_results(vertex.compiled.vertex, vertex, MeasuredStage::Vertex, model));
  }
  return measurement;
}

// ---- The colour write: what a UNORM8 buffer stores for each class ------

std::string colour_write_source() {
  return std::string("precision highp float;\n") + kOperands +
         "void main() {\n"
         "  float x = operand(floor(gl_FragCoord.x)) * one;\n"
         "  gl_FragColor = vec4(x, -x, x * 0.5 + 0.25, 1.0);\n"
         "}\n";
}

MeasureScene colour_write_scene() {
  return MeasureScene(MeasuredStage::Fragment, kQuadVertexSource, colour_write_source(), kClasses, 1);
}

// The first three bytes of each pixel, one pixel per class.
std::vector<uint8_t> colour_bytes(const Framebuffer& frame) {
  const std::vector<uint8_t> rgba = frame.rgba8();
  std::vector<uint8_t> bytes;
  for (int x = 0; x < kClasses && static_cast<size_t>(x) * 4 + 2 < rgba.size(); ++x)
    bytes.insert(bytes.end(), {rgba[x * 4], rgba[x * 4 + 1], rgba[x * 4 + 2]});
  return bytes;
}

std::vector<uint8_t> driver_colour_write(const std::string& driver_name) {
  const MeasureScene measure = colour_write_scene();
  return colour_bytes(make_reference_driver(driver_name)->draw(measure.reference(false)).frame);
}

std::vector<uint8_t> glint_colour_write() {
  const MeasureScene measure = colour_write_scene();
  RenderOptions options;
  options.width = kClasses;
  options.height = 1;
  Renderer renderer(options);
  const RenderResult& result =
      renderer.draw(measure.scene, measure.camera,
                    {MeshPrograms{&measure.compiled.vertex, &measure.compiled.fragment}});
  return colour_bytes(result.frame);
}

// ---- Comparing -----------------------------------------------------------

bool same_value(uint32_t a, uint32_t b) {
  return a == b || (std::isnan(std::bit_cast<float>(a)) && std::isnan(std::bit_cast<float>(b)));
}

// Units in the last place between two finite floats of the same sign.
int64_t ulps_apart(uint32_t a, uint32_t b) {
  const auto ordered = [](uint32_t bits) {
    return (bits & 0x80000000u) ? -static_cast<int64_t>(bits & 0x7fffffffu) : static_cast<int64_t>(bits);
  };
  return std::llabs(ordered(a) - ordered(b));
}

bool is_finite_nonzero(uint32_t bits) {
  const float value = std::bit_cast<float>(bits);
  return std::isfinite(value) && value != 0.0f;
}

std::string value_text(uint32_t bits) {
  const float value = std::bit_cast<float>(bits);
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  if (value == 0.0f) return std::signbit(value) ? "-0" : "+0";
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(value));
  return text;
}

int grid_point(int x, int y, int z) { return x + kClasses * y + kClasses * kClasses * z; }

std::string operands_text(const BuiltinCase& builtin, const int classes[3]) {
  std::string text = kClassNames[classes[0]];
  for (int i = 1; i < builtin.operands; ++i) text += std::string(", ") + kClassNames[classes[i]];
  return text;
}

// Where glint may differ from llvmpipe at a grid point: nowhere when an
// operand or the result is special, within the case's ulps otherwise.
bool agrees(const BuiltinCase& builtin, const int classes[3], uint32_t glint, uint32_t llvmpipe) {
  if (same_value(glint, llvmpipe)) return true;
  for (int i = 0; i < builtin.operands; ++i)
    if (classes[i] < kSpecialClasses) return false;
  if (!is_finite_nonzero(llvmpipe) || !is_finite_nonzero(glint)) return false;
  return ulps_apart(glint, llvmpipe) <= builtin.ordinary_ulps;
}

// ---- The rules themselves, without a driver --------------------------------

// A few of the measured rules, checked on the kernels directly so that they
// hold where no reference driver is installed.
TEST(FloatRules, KernelsFollowLlvmpipeOnNaNInfinitiesAndZeros) {
  using namespace kernels;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const auto bits = [](float value) { return std::bit_cast<uint32_t>(value); };
  EXPECT_EQ(max_real(nan, 0.0f), 0.0f) << "max gives the operand that is not NaN";
  EXPECT_EQ(max_real(0.0f, nan), 0.0f);
  EXPECT_EQ(min_real(nan, -1.5f), -1.5f);
  EXPECT_EQ(bits(max_real(-0.0f, 0.0f)), bits(0.0f)) << "equal operands give the second";
  EXPECT_EQ(bits(max_real(0.0f, -0.0f)), bits(-0.0f));
  EXPECT_EQ(clamp_real(nan, 0.0f, 1.0f), 0.0f);
  EXPECT_EQ(smoothstep_real(0.0f, 1.0f, nan), 0.0f);
  EXPECT_EQ(step_real(nan, 1.0f), 0.0f) << "step is x >= edge";
  EXPECT_EQ(step_real(0.0f, nan), 0.0f);
  EXPECT_EQ(bits(sign_real(nan)), bits(0.0f));
  EXPECT_EQ(bits(sign_real(-0.0f)), bits(0.0f));
  EXPECT_EQ(mix_real(0.0f, inf, inf), inf) << "mix is x + a * (y - x)";
  EXPECT_TRUE(std::isnan(mix_real(-inf, inf, inf)));
  EXPECT_EQ(pow_real(nan, 2.0f), 0.0f) << "pow is 0 wherever x is 0 or NaN";
  EXPECT_EQ(pow_real(0.0f, -1.0f), 0.0f);
  EXPECT_TRUE(std::isnan(pow_real(1.0f, inf))) << "exp2(inf * log2(1)) is NaN";
  EXPECT_TRUE(std::isnan(pow_real(inf, 0.0f)));
  EXPECT_TRUE(std::isnan(pow_real(-2.0f, 2.0f)));
  EXPECT_EQ(pow_real(2.0f, 10.0f), 1024.0f);
  EXPECT_EQ(bits(atan_real(nan)), bits(0.0f)) << "min and max reduce NaN to 1, sign(NaN) is 0";
  EXPECT_EQ(bits(atan_real(-0.0f)), bits(0.0f));
  EXPECT_NEAR(atan2_real(0.0f, 0.0f), 2.3561945f, 1e-5f) << "|x| = |y| counts as tan = 1";
  EXPECT_EQ(real_to_int(nan), INT32_MIN);
  EXPECT_EQ(real_to_int(-inf), INT32_MIN);
  EXPECT_EQ(real_to_int(-2.9f), -2);
}

// ---- Child process: softpipe's measurement into a file --------------------

const char* const kDriverVariable = "GLINT_FLOAT_SEMANTICS_DRIVER";
const char* const kOutputVariable = "GLINT_FLOAT_SEMANTICS_OUTPUT";

void write_results(std::ofstream& out, const std::vector<Results>& all) {
  for (const Results& results : all)
    out.write(reinterpret_cast<const char*>(results.data()), static_cast<std::streamsize>(results.size() * 4));
}

bool read_results(std::ifstream& in, std::vector<Results>& all) {
  for (int i = 0; i < kCaseCount; ++i) {
    Results results(kGridPoints);
    in.read(reinterpret_cast<char*>(results.data()), static_cast<std::streamsize>(results.size() * 4));
    if (!in) return false;
    all.push_back(std::move(results));
  }
  return true;
}

TEST(FloatSemanticsChild, WritesTheMeasurementOfTheDriverItIsGiven) {
  const char* driver = std::getenv(kDriverVariable);
  const char* output = std::getenv(kOutputVariable);
  if (driver == nullptr || output == nullptr) GTEST_SKIP() << "run by FloatSemantics in a child process";
  const Measurement measurement = driver_measurement(driver);
  const std::vector<uint8_t> colours = driver_colour_write(driver);
  std::ofstream out(output, std::ios::binary);
  write_results(out, measurement.fragment);
  write_results(out, measurement.vertex);
  out.write(reinterpret_cast<const char*>(colours.data()), static_cast<std::streamsize>(colours.size()));
  ASSERT_TRUE(out.good());
}

struct ChildMeasurement {
  Measurement measurement;
  std::vector<uint8_t> colours;
  bool complete = false;
};

// Runs this executable again with another Gallium driver (Mesa loads one
// per process) and reads what it measured.
ChildMeasurement measure_in_child(const std::string& driver) {
  ChildMeasurement child;
  char self[4096];
  const ssize_t length = readlink("/proc/self/exe", self, sizeof self - 1);
  if (length <= 0) return child;
  self[length] = '\0';
  const std::string path = std::string(GLINT_BINARY_DIR) + "/float_semantics_" + driver + "_" +
                           std::to_string(::getpid()) + ".bin";
  const std::string command = std::string(kDriverVariable) + "=" + driver + " " + kOutputVariable + "=" + path +
                              " '" + self + "' --gtest_filter=FloatSemanticsChild.* > /dev/null 2>&1";
  const testing_support::Outcome outcome = testing_support::run_command(command);
  EXPECT_EQ(outcome.exit_code, 0) << command;
  std::ifstream in(path, std::ios::binary);
  child.colours.resize(static_cast<size_t>(kClasses) * 3);
  child.complete = read_results(in, child.measurement.fragment) && read_results(in, child.measurement.vertex) &&
                   in.read(reinterpret_cast<char*>(child.colours.data()),
                           static_cast<std::streamsize>(child.colours.size()));
  std::remove(path.c_str());
  return child;
}

// ---- The measurement -------------------------------------------------------

class FloatSemantics : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    llvmpipe_ = new Measurement(driver_measurement("llvmpipe"));
    llvmpipe_colours_ = new std::vector<uint8_t>(driver_colour_write("llvmpipe"));
    softpipe_ = new ChildMeasurement(measure_in_child("softpipe"));
  }
  static void TearDownTestSuite() {
    delete llvmpipe_;
    delete llvmpipe_colours_;
    delete softpipe_;
  }
  static Measurement* llvmpipe_;
  static std::vector<uint8_t>* llvmpipe_colours_;
  static ChildMeasurement* softpipe_;
};

Measurement* FloatSemantics::llvmpipe_ = nullptr;
std::vector<uint8_t>* FloatSemantics::llvmpipe_colours_ = nullptr;
ChildMeasurement* FloatSemantics::softpipe_ = nullptr;

// The table for people: one row per built-in and operand class, with one
// operand at a time set to a special class and the others ordinary.
std::string summary_table(const Measurement& glint, const Measurement& llvmpipe, const Measurement& softpipe) {
  std::ostringstream table;
  table << "| built-in | operands | glint | llvmpipe | softpipe |\n|---|---|---|---|---|\n";
  for (int c = 0; c < kCaseCount; ++c) {
    const BuiltinCase& builtin = kCases[c];
    std::vector<int> seen;
    for (int position = 0; position < builtin.operands; ++position) {
      for (int cls = 0; cls <= kSpecialClasses; ++cls) {
        int classes[3] = {builtin.base[0], builtin.base[1], builtin.base[2]};
        if (cls < kSpecialClasses) classes[position] = cls;
        const int point = grid_point(classes[0], classes[1], classes[2]);
        if (std::find(seen.begin(), seen.end(), point) != seen.end()) continue;
        seen.push_back(point);
        const uint32_t g = glint.fragment[c][point], l = llvmpipe.fragment[c][point];
        const uint32_t s = softpipe.fragment[c][point];
        table << "| " << builtin.name << " | " << operands_text(builtin, classes) << " | " << value_text(g)
              << (same_value(g, l) ? "" : " (≠)") << " | " << value_text(l) << " | " << value_text(s)
              << (same_value(s, l) ? "" : " (≠)") << " |\n";
      }
    }
  }
  return table.str();
}

std::string full_table(const Measurement& glint, const Measurement& llvmpipe, const Measurement& softpipe) {
  std::ostringstream table;
  table << "| stage | built-in | operands | glint | llvmpipe | softpipe |\n|---|---|---|---|---|---|\n";
  for (int stage = 0; stage < 2; ++stage) {
    for (int c = 0; c < kCaseCount; ++c) {
      const BuiltinCase& builtin = kCases[c];
      const auto& of = [&](const Measurement& m) -> const Results& { return stage == 0 ? m.fragment[c] : m.vertex[c]; };
      for (int point = 0; point < kGridPoints; ++point) {
        const int classes[3] = {point % kClasses, point / kClasses % kClasses, point / kClasses / kClasses};
        if ((builtin.operands < 2 && classes[1] != 0) || (builtin.operands < 3 && classes[2] != 0)) continue;
        const uint32_t g = of(glint)[point], l = of(llvmpipe)[point], s = of(softpipe)[point];
        table << "| " << (stage == 0 ? "fragment" : "vertex") << " | " << builtin.name << " | "
              << operands_text(builtin, classes) << " | " << value_text(g) << (same_value(g, l) ? "" : " (≠)")
              << " | " << value_text(l) << " | " << value_text(s) << (same_value(s, l) ? "" : " (≠)") << " |\n";
      }
    }
  }
  return table.str();
}

TEST_F(FloatSemantics, GlintGivesLlvmpipesResultOnEveryBuiltinAndOperandClass) {
  ASSERT_TRUE(softpipe_->complete) << "softpipe measured nothing";
  const Measurement glint = glint_measurement(FloatModel::Fp32);
  int departures = 0, softpipe_departures = 0;
  for (int stage = 0; stage < 2; ++stage) {
    for (int c = 0; c < kCaseCount; ++c) {
      const BuiltinCase& builtin = kCases[c];
      const auto& of = [&](const Measurement& m) -> const Results& { return stage == 0 ? m.fragment[c] : m.vertex[c]; };
      int64_t worst_ulps = 0;
      for (int point = 0; point < kGridPoints; ++point) {
        const int classes[3] = {point % kClasses, point / kClasses % kClasses, point / kClasses / kClasses};
        if ((builtin.operands < 2 && classes[1] != 0) || (builtin.operands < 3 && classes[2] != 0)) continue;
        const uint32_t g = of(glint)[point], l = of(*llvmpipe_)[point];
        if (!same_value(of(softpipe_->measurement)[point], l)) ++softpipe_departures;
        if (same_value(g, l)) continue;
        if (is_finite_nonzero(g) && is_finite_nonzero(l)) worst_ulps = std::max(worst_ulps, ulps_apart(g, l));
        if (agrees(builtin, classes, g, l)) continue;
        ++departures;
        ADD_FAILURE() << (stage == 0 ? "fragment " : "vertex ") << builtin.name << "("
                      << operands_text(builtin, classes) << "): glint " << value_text(g) << ", llvmpipe "
                      << value_text(l);
      }
      if (worst_ulps > 0)
        std::printf("%s %s: ordinary operands up to %lld ulp from llvmpipe\n", stage == 0 ? "fragment" : "vertex",
                    builtin.name, static_cast<long long>(worst_ulps));
    }
  }
  std::ofstream(std::string(GLINT_BINARY_DIR) + "/float_semantics.md")
      << summary_table(glint, *llvmpipe_, softpipe_->measurement);
  std::ofstream(std::string(GLINT_BINARY_DIR) + "/float_semantics_full.md")
      << full_table(glint, *llvmpipe_, softpipe_->measurement);
  std::printf("glint departs from llvmpipe at %d grid points; softpipe departs from llvmpipe at %d\n", departures,
              softpipe_departures);
}

// A result's class as far as precision cannot change it: NaN, each
// infinity, each zero; -1 for a finite nonzero value.
int exact_class(uint32_t bits) {
  const float value = std::bit_cast<float>(bits);
  if (std::isnan(value)) return 0;
  if (std::isinf(value)) return value > 0 ? 1 : 2;
  if (value == 0.0f) return std::signbit(value) ? 4 : 3;
  return -1;
}

// The Fp64 reference computes every op with the same rules in double, so
// where every operand is NaN, an infinity or a zero (no denormal, which
// float flushes and double keeps, and no ordinary value, whose rounding
// double changes) and llvmpipe's result is one of those too, it gives the same.
TEST_F(FloatSemantics, Fp64ModelKeepsLlvmpipesNaNInfinityAndZeroResults) {
  const Measurement wide = glint_measurement(FloatModel::Fp64);
  for (int stage = 0; stage < 2; ++stage) {
    for (int c = 0; c < kCaseCount; ++c) {
      const BuiltinCase& builtin = kCases[c];
      const Results& fp64 = stage == 0 ? wide.fragment[c] : wide.vertex[c];
      const Results& llvmpipe = stage == 0 ? llvmpipe_->fragment[c] : llvmpipe_->vertex[c];
      for (int point = 0; point < kGridPoints; ++point) {
        const int classes[3] = {point % kClasses, point / kClasses % kClasses, point / kClasses / kClasses};
        if ((builtin.operands < 2 && classes[1] != 0) || (builtin.operands < 3 && classes[2] != 0)) continue;
        bool exact_operands = true;
        for (int i = 0; i < builtin.operands; ++i) exact_operands &= classes[i] < 5;
        if (!exact_operands || exact_class(llvmpipe[point]) < 0) continue;
        EXPECT_EQ(exact_class(fp64[point]), exact_class(llvmpipe[point]))
            << (stage == 0 ? "fragment " : "vertex ") << builtin.name << "(" << operands_text(builtin, classes)
            << "): Fp64 " << value_text(fp64[point]) << ", llvmpipe " << value_text(llvmpipe[point]);
      }
    }
  }
}

TEST_F(FloatSemantics, ColourWriteStoresWhatLlvmpipeStores) {
  ASSERT_TRUE(softpipe_->complete);
  const std::vector<uint8_t> glint = glint_colour_write();
  ASSERT_EQ(glint.size(), llvmpipe_colours_->size());
  ASSERT_EQ(softpipe_->colours.size(), llvmpipe_colours_->size());
  std::ostringstream table;
  table << "| x | channel | glint | llvmpipe | softpipe |\n|---|---|---|---|---|\n";
  const char* const channels[] = {"x", "-x", "x * 0.5 + 0.25"};
  for (int cls = 0; cls < kClasses; ++cls) {
    for (int channel = 0; channel < 3; ++channel) {
      const size_t i = static_cast<size_t>(cls) * 3 + channel;
      table << "| " << kClassNames[cls] << " | " << channels[channel] << " | " << int{glint[i]} << " | "
            << int{(*llvmpipe_colours_)[i]} << " | " << int{softpipe_->colours[i]} << " |\n";
    }
  }
  std::ofstream(std::string(GLINT_BINARY_DIR) + "/float_semantics_colour_write.md") << table.str();
  for (int cls = 0; cls < kClasses; ++cls) {
    for (int channel = 0; channel < 3; ++channel) {
      const size_t i = static_cast<size_t>(cls) * 3 + channel;
      EXPECT_EQ(int{glint[i]}, int{(*llvmpipe_colours_)[i]}) << "class " << kClassNames[cls] << " channel " << channel
                                                             << " (softpipe " << int{softpipe_->colours[i]} << ")";
    }
  }
}

}  // namespace
}  // namespace glint
