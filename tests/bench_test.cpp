// glint bench: the command runs end to end on a tiny frame and its JSON
// carries every field with sane values. No timing is asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glint_process.h"
#include "runtime/reference/reference_driver.h"
#include "tools/bench/report.h"
#include "tools/scene/reference_input.h"
#include "tools/scene/scene_input.h"

namespace glint {
namespace {

using testing_support::glint_command;
using testing_support::run_command;

nlohmann::json bench_json(const std::string& arguments) {
  const testing_support::Outcome outcome = run_command(glint_command("bench " + arguments + " --json 2>/dev/null"));
  EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
  try {
    return nlohmann::json::parse(outcome.output);
  } catch (const std::exception& error) {
    ADD_FAILURE() << "not JSON: " << error.what() << "\n" << outcome.output;
    return {};
  }
}

void expect_positive_number(const nlohmann::json& scene, const char* field) {
  ASSERT_TRUE(scene.contains(field)) << field;
  ASSERT_TRUE(scene[field].is_number()) << field << " = " << scene[field].dump();
  EXPECT_GT(scene[field].get<double>(), 0.0) << field;
}

TEST(Bench, JsonHasEveryFieldWithSaneValues) {
  const nlohmann::json result = bench_json("--size 40x30 --frames 1 --threads 2");
  ASSERT_TRUE(result.contains("scenes"));
  ASSERT_EQ(result["scenes"].size(), 1u);
  const nlohmann::json& scene = result["scenes"][0];
  ASSERT_TRUE(scene["scene"].is_string());
  EXPECT_NE(scene["scene"].get<std::string>().find("phong"), std::string::npos)
      << "the default is the lecture's Phong sample: " << scene["scene"];
  EXPECT_EQ(scene["width"], 40);
  EXPECT_EQ(scene["height"], 30);
  EXPECT_EQ(scene["threads"], 2);
  for (const char* field :
       {"interp_ms", "llvmpipe_ms", "softpipe_ms", "parse_ms", "load_ms", "trace_ms", "show_ms", "peak_rss_mb",
        "render_process_ms", "llvmpipe_process_ms"}) {
    expect_positive_number(scene, field);
  }
  // The whole processes are not compared with this process's own load: that is
  // one cold sample against the median of three, and on a loaded machine either
  // may be the longer. The load is timed around the parse, so it holds it.
  EXPECT_GE(scene["load_ms"].get<double>(), scene["parse_ms"].get<double>());
  // A frame, a parse or a trace taking a minute would mean a broken clock or unit.
  for (const char* field :
       {"interp_ms", "llvmpipe_ms", "softpipe_ms", "parse_ms", "load_ms", "trace_ms", "show_ms", "render_process_ms",
        "llvmpipe_process_ms"}) {
    EXPECT_LT(scene[field].get<double>(), 60000.0) << field;
  }
  EXPECT_GT(scene["peak_rss_mb"].get<double>(), 1.0);
  EXPECT_LT(scene["peak_rss_mb"].get<double>(), 4096.0);
  EXPECT_EQ(scene["triangles"], 4000) << "TorusKnotGeometry(1, 0.3, 100, 20)";
}

TEST(Bench, SeveralScenesGiveOneEntryEach) {
  const std::string page = std::string(GLINT_SOURCE_DIR) + "/samples/w06_task1_gouraud.html";
  const nlohmann::json result =
      bench_json(page + "#gouraud_lambert.vert,gouraud_lambert.frag " + page +
                 "#gouraud_phong.vert,gouraud_phong.frag --size 16x16 --frames 1 --threads 1");
  ASSERT_EQ(result["scenes"].size(), 2u);
  EXPECT_NE(result["scenes"][0]["scene"].get<std::string>().find("gouraud_lambert"), std::string::npos);
  EXPECT_NE(result["scenes"][1]["scene"].get<std::string>().find("gouraud_phong"), std::string::npos);
  EXPECT_EQ(result["scenes"][1]["threads"], 1);
}

TEST(Bench, TablePrintsTheRatios) {
  const testing_support::Outcome outcome =
      run_command(glint_command("bench --size 16x16 --frames 1 --threads 1 2>/dev/null"));
  ASSERT_EQ(outcome.exit_code, 0);
  EXPECT_NE(outcome.output.find("interpreter / llvmpipe"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.output.find("interpreter / softpipe"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.output.find("parse + lowering"), std::string::npos) << outcome.output;
}

// The bench's llvmpipe frame must draw what the reference draw does, or its
// time would be of another picture.
TEST(Bench, ApplicationFramesDrawTheReferencePicture) {
  SceneOptions options;
  options.input = std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag";
  options.size = "64x48";
  const LoadedScene loaded = load_scene_input(options);
  ASSERT_TRUE(loaded.ok());
  std::vector<std::string> warnings;
  ReferenceInput input = make_reference_input(loaded, options.width, options.height, true, warnings);
  input.scene.capture_vertex_outputs = false;
  std::unique_ptr<ReferenceDriver> driver = make_reference_driver("llvmpipe", ReferenceDriverOptions{2});
  const ReferenceFrame reference = driver->draw(input.scene);
  const ApplicationFrames timed = driver->time_application_frames(input.scene, 3);
  ASSERT_EQ(timed.frame_ms.size(), 3u);
  for (double frame_ms : timed.frame_ms) EXPECT_GT(frame_ms, 0.0);
  ASSERT_EQ(timed.frame.width, 64);
  ASSERT_EQ(timed.frame.height, 48);
  ASSERT_EQ(timed.frame.color.size(), reference.frame.color.size());
  size_t differing = 0, lit = 0;
  for (size_t i = 0; i < reference.frame.color.size(); ++i) {
    if (timed.frame.color[i] != reference.frame.color[i]) ++differing;
    if (i % 4 != 3 && reference.frame.color[i] > 0.0f) ++lit;
  }
  EXPECT_EQ(differing, 0u);
  EXPECT_GT(lit, 100u) << "the knot is drawn and lit";
}

TEST(Bench, OutputSaysWhatEachColumnTimes) {
  const nlohmann::json result = bench_json("--size 16x16 --frames 1 --threads 1");
  ASSERT_TRUE(result.contains("columns"));
  const nlohmann::json& scene = result["scenes"][0];
  for (const auto& [field, value] : scene.items()) {
    if (field == "scene" || field == "width" || field == "height" || field == "threads" || field == "frames" ||
        field == "triangles")
      continue;
    EXPECT_TRUE(result["columns"].contains(field)) << field << " is not described";
  }
  const std::string llvmpipe = result["columns"]["llvmpipe_ms"].get<std::string>();
  EXPECT_NE(llvmpipe.find("glFinish"), std::string::npos) << llvmpipe;
  EXPECT_NE(llvmpipe.find("read-back after"), std::string::npos) << llvmpipe;

  const testing_support::Outcome table =
      run_command(glint_command("bench --size 16x16 --frames 1 --threads 1 2>/dev/null"));
  const testing_support::Outcome help = run_command(glint_command("bench --help"));
  EXPECT_EQ(help.exit_code, 0);
  for (const BenchColumn& column : bench_columns()) {
    EXPECT_NE(table.output.find(std::string(column.label) + ": " + column.times), std::string::npos)
        << column.field << " in the table:\n" << table.output;
    EXPECT_NE(help.output.find(std::string("(") + column.field + "): " + column.times), std::string::npos)
        << column.field << " in --help:\n" << help.output;
  }
}

TEST(Bench, BadInputIsAUsageError) {
  EXPECT_EQ(run_command(glint_command("bench /nonexistent/scene.json --frames 1 2>/dev/null")).exit_code, 2);
  EXPECT_EQ(run_command(glint_command("bench --frames 0 2>/dev/null")).exit_code, 2);
}

// The names of everything under `folder`, to see that a bench wrote nothing there.
std::vector<std::string> listing(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) names.push_back(entry.path().string());
  std::sort(names.begin(), names.end());
  return names;
}

// --grade times whole glint grade processes of the submissions given, into
// output folders of its own: the submissions' folders stay as they were.
TEST(Bench, GradeTimesWholeGradeProcesses) {
  const std::string labelled = std::string(GLINT_SOURCE_DIR) + "/tests/data/grade/labelled";
  const std::vector<std::string> before = listing(labelled + "/t2_phong_eye");
  const nlohmann::json result = bench_json("--grade " + std::string(GLINT_SOURCE_DIR) +
                                           "/samples/assignments/w06/assignment.toml " + labelled + "/t2_phong_eye " +
                                           labelled + "/t5_toon_step --jobs 2");
  ASSERT_TRUE(result.contains("grade")) << result.dump();
  const nlohmann::json& grade = result["grade"];
  EXPECT_EQ(grade["submissions"], 2);
  EXPECT_EQ(grade["jobs"], 2);
  ASSERT_EQ(grade["run_seconds"].size(), 3u);
  std::vector<double> runs;
  for (const nlohmann::json& seconds : grade["run_seconds"]) runs.push_back(seconds.get<double>());
  for (double seconds : runs) {
    EXPECT_GT(seconds, 0.0);
    EXPECT_LT(seconds, 600.0) << "a broken clock or unit";
  }
  std::sort(runs.begin(), runs.end());
  EXPECT_EQ(grade["median_seconds"].get<double>(), runs[1]);
  EXPECT_NE(grade["times"].get<std::string>().find("whole glint grade"), std::string::npos);
  EXPECT_EQ(listing(labelled + "/t2_phong_eye"), before);
}

TEST(Bench, GradeBadInputSaysWhyAndExitsWithTwo) {
  const std::string assignment = std::string(GLINT_SOURCE_DIR) + "/samples/assignments/w06/assignment.toml";
  const std::string submission = std::string(GLINT_SOURCE_DIR) + "/tests/data/grade/labelled/t2_phong_eye";
  const testing_support::Outcome none = run_command(glint_command("bench --grade " + assignment + " 2>&1"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.output.find("--grade needs the submissions to grade"), std::string::npos) << none.output;
  const testing_support::Outcome missing = run_command(glint_command("bench --grade /nonexistent.toml " + submission + " 2>&1"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("cannot read the assignment '/nonexistent.toml'"), std::string::npos) << missing.output;
  // An assignment glint grade refuses: its own message, then what to run.
  const testing_support::Outcome broken =
      run_command(glint_command("bench --grade " + std::string(GLINT_SOURCE_DIR) + "/README.md " + submission + " 2>&1"));
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.output.find("glint grade exited with 2, so the class could not be timed"), std::string::npos)
      << broken.output;
  EXPECT_NE(broken.output.find("run it to see why: glint grade "), std::string::npos) << broken.output;
  // The assignment fixes the frame, so a frame option would change nothing.
  const testing_support::Outcome sized =
      run_command(glint_command("bench --grade " + assignment + " " + submission + " --size 64x64 2>&1"));
  EXPECT_EQ(sized.exit_code, 2);
  EXPECT_NE(sized.output.find("--size does not apply to --grade"), std::string::npos) << sized.output;
  const testing_support::Outcome jobs = run_command(glint_command("bench --jobs 2 --frames 1 --size 8x8 2>&1"));
  EXPECT_EQ(jobs.exit_code, 2);
  EXPECT_NE(jobs.output.find("--jobs goes with --grade"), std::string::npos) << jobs.output;
}

// scripts/mixed-class.sh writes the class `glint bench --grade` times: 30
// students, each task from another labelled submission, and never writes
// over a folder that exists.
TEST(Bench, MixedClassHasThirtyStudentsOfFiveTasks) {
  const std::string folder = std::string(GLINT_BINARY_DIR) + "/bench_test_mixed_class";
  std::filesystem::remove_all(folder);
  const std::string script = std::string(GLINT_SOURCE_DIR) + "/scripts/mixed-class.sh ";
  ASSERT_EQ(run_command(script + folder + " >/dev/null 2>&1").exit_code, 0);
  size_t students = 0;
  std::set<std::string> pages_of_task1;
  for (const auto& student : std::filesystem::directory_iterator(folder)) {
    ++students;
    for (int task = 1; task <= 5; ++task)
      EXPECT_TRUE(std::filesystem::is_directory(student.path() / ("task" + std::to_string(task)))) << student.path();
    for (const auto& file : std::filesystem::directory_iterator(student.path() / "task1"))
      if (file.path().extension() == ".html") pages_of_task1.insert(file.path().filename().string());
  }
  EXPECT_EQ(students, 30u);
  EXPECT_GT(pages_of_task1.size(), 1u) << "the tasks come from several labelled submissions";
  const testing_support::Outcome again = run_command(script + folder + " 2>&1");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("exists"), std::string::npos) << again.output;
  std::filesystem::remove_all(folder);
}

TEST(Bench, ShaderErrorsExitWithOne) {
  const std::string directory = std::string(GLINT_BINARY_DIR) + "/bench_test_shaders";
  std::filesystem::create_directories(directory);
  std::ofstream(directory + "/broken.vert") << "void main() { gl_Position = vec4(position, 1.0); }\n";
  std::ofstream(directory + "/broken.frag") << "void main() { gl_FragColor = undeclared; }\n";
  const testing_support::Outcome outcome = run_command(glint_command(
      "bench --vertex " + directory + "/broken.vert --fragment " + directory + "/broken.frag --size 8x8 --frames 1 "
      "2>/dev/null"));
  EXPECT_EQ(outcome.exit_code, 1);
}

}  // namespace
}  // namespace glint
