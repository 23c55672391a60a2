// Runs `glint diff --modes` (and --plot, --precision) as a user would: the
// rows, their errors against fp64 and llvmpipe, the chart PNG, and refusals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "runtime/pipeline/render.h"
#include "tests/glint_process.h"
#include "runtime/image.h"

namespace fs = std::filesystem;

namespace glint {
namespace {

using testing_support::Outcome;

Outcome run_glint(const std::string& arguments, bool with_errors = true) {
  return testing_support::run_command(testing_support::glint_command(arguments) + (with_errors ? " 2>&1" : " 2>/dev/null"));
}

std::string phong_page() {
  return std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag";
}

class DiffModesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder = fs::temp_directory_path() / ("glint_diff_modes_test_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(folder);
  }
  void TearDown() override { fs::remove_all(folder); }
  std::string path(const std::string& name) const { return (folder / name).string(); }
  fs::path folder;
};

TEST_F(DiffModesTest, JsonHasEveryModeAndDriverWithErrorsAndAPlot) {
  const std::string plot = path("modes.png");
  Outcome run = run_glint("diff --modes --json --size 48x48 --frames 1 --plot " + plot + " " + phong_page(), false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  nlohmann::json report = nlohmann::json::parse(run.output);
  ASSERT_EQ(report["rows"].size(), 5u);
  std::set<std::string> names;
  for (const nlohmann::json& row : report["rows"]) {
    names.insert(row["name"].get<std::string>());
    EXPECT_GT(row["frame_ms"].get<double>(), 0.0) << row["name"];
    EXPECT_GT(row["vs_fp64"]["pixels"].get<uint64_t>(), 100u) << row["name"];
    // Every side draws the same lit sphere: all agree within a few levels.
    EXPECT_LE(row["vs_llvmpipe"]["max"].get<int>(), 4) << row["name"];
  }
  EXPECT_EQ(names, (std::set<std::string>{"interpreter fp32", "interpreter fp64", "interpreter fp16", "llvmpipe",
                                          "softpipe"}));
  const nlohmann::json& fp64 = report["rows"][1];
  EXPECT_EQ(fp64["precision"], "fp64");
  EXPECT_EQ(fp64["vs_fp64"]["max"], 0);
  EXPECT_EQ(fp64["vs_fp64"]["within_1"], 1.0);
  const nlohmann::json& llvmpipe = report["rows"][3];
  EXPECT_EQ(llvmpipe["vs_llvmpipe"]["max"], 0);
  EXPECT_NE(llvmpipe["renderer"].get<std::string>().find("llvmpipe"), std::string::npos);
  // The child process really loaded the other driver.
  EXPECT_NE(report["rows"][4]["renderer"].get<std::string>().find("softpipe"), std::string::npos);
  EXPECT_GT(report["glint_setup"]["parse_ms"].get<double>(), 0.0);
  EXPECT_GT(report["glint_setup"]["lowering_ms"].get<double>(), 0.0);

  int width = 0, height = 0;
  std::vector<uint8_t> image = read_png(plot, width, height);
  EXPECT_EQ(width, 720);
  EXPECT_EQ(height, 440);
  // The five rows' colours, in the order the plot gives them.
  const uint8_t colors[5][3] = {{214, 39, 40}, {31, 119, 180}, {44, 160, 44}, {148, 103, 189}, {255, 127, 14}};
  size_t dark = 0, of_color[5] = {};
  for (size_t i = 0; i + 3 < image.size(); i += 4) {
    dark += image[i] == 0 && image[i + 1] == 0 && image[i + 2] == 0;
    for (int row = 0; row < 5; ++row)
      of_color[row] += image[i] == colors[row][0] && image[i + 1] == colors[row][1] && image[i + 2] == colors[row][2];
  }
  EXPECT_GT(dark, 500u);  // axes, ticks and text
  // A marker may hide another measured at the same spot, but labels are
  // stacked, so every row's label shows in its colour.
  for (int row = 0; row < 5; ++row) EXPECT_GT(of_color[row], 20u) << "row " << row;
}

TEST_F(DiffModesTest, TableNamesEveryRowAndTheSetupParts) {
  Outcome run = run_glint("diff --modes --size 32x32 --frames 1 --driver softpipe " + phong_page(), false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* expected : {"interpreter fp32", "interpreter fp64", "interpreter fp16", "llvmpipe", "softpipe",
                               "vs fp64", "vs llvmpipe", "parse", "lowering"}) {
    EXPECT_NE(run.output.find(expected), std::string::npos) << expected << "\n" << run.output;
  }
}

TEST_F(DiffModesTest, PlotNeverOverwritesAnInputAndNeedsModes) {
  const std::string page = path("page.html");
  fs::copy_file(std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html", page);
  const auto size_before = fs::file_size(page);
  Outcome run = run_glint("diff --modes --size 16x16 --frames 1 --plot " + page + " " + page +
                          "#phong.vert,phong_phong.frag");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(fs::file_size(page), size_before);
  run = run_glint("diff --size 16x16 --frames 1 --plot " + path("p.png") + " " + phong_page());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_FALSE(fs::exists(path("p.png")));
}

TEST_F(DiffModesTest, PrecisionOptionIsSharedAndChecked) {
  for (const char* precision : {"fp32", "fp64", "fp16"}) {
    Outcome run = run_glint(std::string("render --size 24x24 --precision ") + precision + " -o " +
                            path(std::string(precision) + ".png") + " " + phong_page());
    EXPECT_EQ(run.exit_code, 0) << precision << ": " << run.output;
    EXPECT_TRUE(fs::exists(path(std::string(precision) + ".png"))) << precision;
  }
  Outcome run = run_glint("render --size 24x24 --precision fp8 -o " + path("bad.png") + " " + phong_page());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  run = run_glint("diff --size 24x24 --frames 1 --precision fp64 --json " + phong_page(), false);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(nlohmann::json::parse(run.output)["timing"]["glint"].contains("lowering_ms"));
}

}  // namespace
}  // namespace glint
