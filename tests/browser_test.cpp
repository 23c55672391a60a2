// Cross-checks `glint render` against three.js r92 itself, drawn by headless Chromium with WebGL 1
// on SwiftShader (tests/browser/render_threejs.mjs), on r92 scenes: the lecture's, the samples'
// and those generated with r92 in tests/data/browser/. This is the acceptance test of "Run the
// lecture's shaders": away from 1-pixel edges at least 99.9% of pixels within 2/255, and at most
// 0.1% of covered pixels covered by one side only.
//
// Coverage is exact: both sides also draw each scene with every fragment shader replaced by one
// that writes white, so a pixel is covered when some triangle's fragment landed on it. Colour is
// compared on interior pixels only: covered, with all 8 neighbours covered, on both sides.
// Scripts/setup-browser.sh installs Chromium and three.js r92; without them this test fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <tuple>
#include <vector>

#include "runtime/pipeline/render.h"
#include "runtime/image.h"

namespace fs = std::filesystem;

namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 320;
constexpr int kColourTolerance = 2;               // in 1/255 steps, per channel
constexpr double kMinimumWithinFraction = 0.999;  // of interior pixels
constexpr double kMaximumOneSideFraction = 0.001;  // of pixels covered on either side
// The browser script stops itself after 60 s. Starting Chromium and three.js costs several
// seconds, a drawing about one on a loaded machine: this many per run stays well inside the limit.
constexpr size_t kDrawingsPerBrowserRun = 16;

// Every fragment of every mesh writes white, with the precision statement a RawShaderMaterial needs.
const char* const kWhiteFragmentShader = "precision highp float;\nvoid main()\n{\n    gl_FragColor = vec4( 1.0 );\n}\n";

const fs::path kSourceDir = GLINT_SOURCE_DIR;
const fs::path kOutputDir = fs::path(GLINT_BINARY_DIR) / "browser_check";

struct SceneCase {
  std::string name;
  fs::path file;
};

std::vector<fs::path> json_files_in(const fs::path& folder) {
  std::vector<fs::path> files;
  if (fs::is_directory(folder)) {
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<SceneCase> scene_cases() {
  std::vector<SceneCase> cases{{"lecture_gouraud_lambert",
                                fs::path(GLINT_SHARED_DIR) / "threejs-r92" / "example_scene_gouraud_lambert.json"}};
  for (const fs::path& file : json_files_in(kSourceDir / "samples" / "scenes")) {
    cases.push_back({"sample_" + file.stem().string(), file});
  }
  for (const fs::path& file : json_files_in(kSourceDir / "tests" / "data" / "browser")) {
    cases.push_back({file.stem().string(), file});
  }
  return cases;
}

int run_logged(const std::string& command, const fs::path& log) {
  const std::string line = command + " > '" + log.string() + "' 2>&1";
  const int status = std::system(line.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// The same scene with every material's fragment shader writing white: its image is the coverage mask.
void write_white_variant(const fs::path& scene, const fs::path& output) {
  nlohmann::json json = nlohmann::json::parse(read_text(scene));
  for (auto& material : json["materials"]) {
    if (material.contains("fragmentShader")) material["fragmentShader"] = kWhiteFragmentShader;
  }
  std::ofstream(output, std::ios::binary) << json.dump();
}

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
  bool ok() const { return width == kWidth && height == kHeight && rgba.size() == size_t(kWidth) * kHeight * 4; }
};

Image load(const fs::path& path) {
  Image image;
  if (fs::exists(path)) image.rgba = glint::read_png(path.string(), image.width, image.height);
  return image;
}

struct Comparison {
  size_t glint_covered = 0, browser_covered = 0, either_covered = 0, one_side = 0;
  size_t interior = 0, interior_within = 0, interior_lit = 0;
  int max_difference = 0;
  double one_side_fraction() const { return either_covered ? double(one_side) / either_covered : 1.0; }
  double within_fraction() const { return interior ? double(interior_within) / interior : 0.0; }
};

Comparison compare(const Image& glint, const Image& glint_white, const Image& browser, const Image& browser_white) {
  const int width = glint.width, height = glint.height;
  // The white pass writes 255 where covered and leaves the clear colour 0 elsewhere.
  auto covered = [&](const Image& mask, int x, int y) { return mask.rgba[(size_t(y) * width + x) * 4] >= 128; };
  Comparison result;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool by_glint = covered(glint_white, x, y), by_browser = covered(browser_white, x, y);
      result.glint_covered += by_glint;
      result.browser_covered += by_browser;
      result.either_covered += by_glint || by_browser;
      result.one_side += by_glint != by_browser;
    }
  }
  for (int y = 1; y + 1 < height; ++y) {
    for (int x = 1; x + 1 < width; ++x) {
      bool interior = true;
      for (int dy = -1; dy <= 1 && interior; ++dy) {
        for (int dx = -1; dx <= 1 && interior; ++dx) {
          interior = covered(glint_white, x + dx, y + dy) && covered(browser_white, x + dx, y + dy);
        }
      }
      if (!interior) continue;
      ++result.interior;
      const size_t at = (size_t(y) * width + x) * 4;
      int difference = 0;
      for (int channel = 0; channel < 4; ++channel) {
        difference = std::max(difference, std::abs(int(glint.rgba[at + channel]) - int(browser.rgba[at + channel])));
      }
      result.max_difference = std::max(result.max_difference, difference);
      result.interior_within += difference <= kColourTolerance;
      result.interior_lit += browser.rgba[at] + browser.rgba[at + 1] + browser.rgba[at + 2] > 0;
    }
  }
  return result;
}

struct Renders {
  std::string glint_failures;    // one line per failed glint run, with its log
  std::string browser_failures;  // the browser script's own messages when it failed
  double glint_seconds = 0, browser_seconds = 0;
};

fs::path image_path(const SceneCase& scene, const std::string& side, bool white) {
  return kOutputDir / (scene.name + (white ? ".white." : ".") + side + ".png");
}
fs::path white_scene_path(const SceneCase& scene) { return kOutputDir / (scene.name + ".white.json"); }

std::string size_argument() { return std::to_string(kWidth) + "x" + std::to_string(kHeight); }

std::string render_with_glint(const std::vector<SceneCase>& scenes) {
  std::string failures;
  for (const SceneCase& scene : scenes) {
    for (bool white : {false, true}) {
      const fs::path input = white ? white_scene_path(scene) : scene.file;
      const fs::path log = kOutputDir / (scene.name + (white ? ".white" : "") + ".glint.log");
      const std::string command = "timeout 120 '" + std::string(GLINT_BINARY_DIR) + "/glint' render '" +
                                  input.string() + "' --size " + size_argument() + " -q -o '" +
                                  image_path(scene, "glint", white).string() + "'";
      const int exit_code = run_logged(command, log);
      if (exit_code != 0) {
        failures += scene.name + (white ? " (white)" : "") + ": glint exited " + std::to_string(exit_code) + "\n" +
                    read_text(log).substr(0, 2000) + "\n";
      }
    }
  }
  return failures;
}

std::string render_with_browser(const std::vector<SceneCase>& scenes) {
  std::vector<std::pair<fs::path, fs::path>> jobs;
  for (bool white : {false, true}) {
    for (const SceneCase& scene : scenes) {
      jobs.emplace_back(white ? white_scene_path(scene) : scene.file, image_path(scene, "browser", white));
    }
  }
  std::string failures;
  for (size_t first = 0, run = 0; first < jobs.size(); first += kDrawingsPerBrowserRun, ++run) {
    std::string command = "node '" + (kSourceDir / "tests" / "browser" / "render_threejs.mjs").string() +
                          "' --size " + size_argument();
    for (size_t i = first; i < std::min(jobs.size(), first + kDrawingsPerBrowserRun); ++i) {
      command += " '" + jobs[i].first.string() + "' '" + jobs[i].second.string() + "'";
    }
    const fs::path log = kOutputDir / ("browser_run_" + std::to_string(run) + ".log");
    const int exit_code = run_logged(command, log);
    if (exit_code != 0) {
      failures += "render_threejs.mjs exited " + std::to_string(exit_code) + ":\n" + read_text(log).substr(0, 4000);
    }
  }
  return failures;
}

class BrowserCheck : public ::testing::TestWithParam<SceneCase> {
 public:
  // Both renderers draw every scene once for the whole suite: starting Chromium costs seconds.
  static void SetUpTestSuite() {
    fs::remove_all(kOutputDir);
    fs::create_directories(kOutputDir);
    const std::vector<SceneCase> scenes = scene_cases();
    for (const SceneCase& scene : scenes) write_white_variant(scene.file, white_scene_path(scene));
    renders_ = new Renders;
    using clock = std::chrono::steady_clock;
    const auto started = clock::now();
    // glint runs beside the browser; each uses about one core.
    auto glint = std::async(std::launch::async, [&scenes, started] {
      std::string failures = render_with_glint(scenes);
      return std::make_pair(failures, std::chrono::duration<double>(clock::now() - started).count());
    });
    renders_->browser_failures = render_with_browser(scenes);
    renders_->browser_seconds = std::chrono::duration<double>(clock::now() - started).count();
    std::tie(renders_->glint_failures, renders_->glint_seconds) = glint.get();
    std::cout << "browser check: " << scenes.size() << " scenes at " << size_argument() << ", glint "
              << std::fixed << std::setprecision(1) << renders_->glint_seconds << " s, browser "
              << renders_->browser_seconds << " s (images in " << kOutputDir.string() << ")\n";
  }
  static void TearDownTestSuite() {
    delete renders_;
    renders_ = nullptr;
  }

 protected:
  static Renders* renders_;
};

Renders* BrowserCheck::renders_ = nullptr;

TEST(BrowserSetup, ChromiumAndThreeR92AreInstalled) {
  EXPECT_TRUE(fs::exists("/usr/bin/chromium")) << "no /usr/bin/chromium: run scripts/setup-browser.sh";
  const fs::path three = kSourceDir / "tests" / "browser" / "node_modules" / "three" / "package.json";
  ASSERT_TRUE(fs::exists(three)) << "three.js is not installed: run scripts/setup-browser.sh";
  EXPECT_EQ(nlohmann::json::parse(read_text(three)).value("version", ""), "0.92.0");
}

Image filled(uint8_t value) {
  Image image;
  image.width = kWidth;
  image.height = kHeight;
  image.rgba.assign(size_t(kWidth) * kHeight * 4, value);
  for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  return image;
}

void paint(Image& image, int x, int y, uint8_t value) {
  for (int channel = 0; channel < 3; ++channel) image.rgba[(size_t(y) * kWidth + x) * 4 + channel] = value;
}

TEST(BrowserComparison, CountsOneSidedCoverageAndColoursOutsideTheTolerance) {
  Image glint = filled(100), browser = filled(100), glint_white = filled(0), browser_white = filled(0);
  // A 10x10 square covered by both, plus one pixel that only glint covers.
  for (int y = 10; y < 20; ++y) {
    for (int x = 10; x < 20; ++x) {
      paint(glint_white, x, y, 255);
      paint(browser_white, x, y, 255);
    }
  }
  paint(glint_white, 30, 30, 255);
  paint(browser, 15, 15, 102);  // within 2/255
  paint(browser, 16, 16, 103);  // outside
  paint(browser, 10, 10, 0);    // an edge pixel: not interior, so not compared
  const Comparison result = compare(glint, glint_white, browser, browser_white);
  EXPECT_EQ(result.glint_covered, 101u);
  EXPECT_EQ(result.browser_covered, 100u);
  EXPECT_EQ(result.one_side, 1u);
  EXPECT_EQ(result.interior, 64u);
  EXPECT_EQ(result.interior_within, 63u);
  EXPECT_EQ(result.max_difference, 3);
}

TEST_P(BrowserCheck, MatchesThreeR92InChromium) {
  const SceneCase& scene = GetParam();
  ASSERT_NE(renders_, nullptr);
  const Image glint = load(image_path(scene, "glint", false));
  const Image glint_white = load(image_path(scene, "glint", true));
  const Image browser = load(image_path(scene, "browser", false));
  const Image browser_white = load(image_path(scene, "browser", true));
  ASSERT_TRUE(glint.ok() && glint_white.ok()) << "glint did not draw " << scene.name << ":\n"
                                              << renders_->glint_failures;
  ASSERT_TRUE(browser.ok() && browser_white.ok()) << "three.js r92 in Chromium did not draw " << scene.name
                                                  << ":\n" << renders_->browser_failures;

  const Comparison result = compare(glint, glint_white, browser, browser_white);
  std::cout << "browser check: " << std::left << std::setw(28) << scene.name << std::right << " covered glint "
            << result.glint_covered << " browser " << result.browser_covered << ", one side only " << result.one_side
            << " (" << std::fixed << std::setprecision(3) << 100.0 * result.one_side_fraction() << "%)"
            << ", interior " << result.interior << ", within 2/255 " << result.interior_within << " ("
            << 100.0 * result.within_fraction() << "%), max difference " << result.max_difference << "/255\n";

  // A scene that draws next to nothing, or only black, would pass without proving anything.
  EXPECT_GT(result.either_covered, size_t(kWidth) * kHeight / 100) << scene.name << " covers almost nothing";
  EXPECT_GT(result.interior_lit, result.interior / 10) << scene.name << " is almost all black inside";
  EXPECT_LE(result.one_side_fraction(), kMaximumOneSideFraction) << scene.name << ": coverage differs";
  EXPECT_GE(result.within_fraction(), kMinimumWithinFraction) << scene.name << ": colours differ";
}

INSTANTIATE_TEST_SUITE_P(Scenes, BrowserCheck, ::testing::ValuesIn(scene_cases()),
                         [](const ::testing::TestParamInfo<SceneCase>& info) { return info.param.name; });

}  // namespace
