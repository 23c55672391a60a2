// glint diff's comparison (tools/diff/frame_diff.h) against llvmpipe: the
// worst pixel it names is opened by the command it prints, and that pixel's
// fragment is the colour the report gives for glint.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tools/diff/frame_diff.h"
#include "tools/trace/trace_report.h"

namespace glint {
namespace {

TEST(FrameDiff, TheWorstPixelIsNamedWithTheCommandThatOpensIt) {
  SceneOptions scene;
  scene.input = std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag";
  scene.size = "96x96";
  // mediump as fp16 departs from the driver's fp32, so some pixel differs most.
  scene.float_model = FloatModel::MediumpAsFp16;
  LoadedScene loaded = load_scene_input(scene);
  ASSERT_TRUE(loaded.ok());
  FrameDiffOptions options;
  options.frames = 1;
  const FrameDiff diff = run_frame_diff(loaded, scene, options, 0.0);
  const ShadingStatistics& shading = diff.report.frame.shading.both;
  ASSERT_GT(shading.max_difference, 0);
  ASSERT_GE(shading.worst_x, 0);

  const std::string command = debug_pixel_command(scene, ImagePixel{shading.worst_x, shading.worst_y});
  EXPECT_NE(format_frame_diff_text(diff, scene).find("open it: " + command), std::string::npos);
  EXPECT_EQ(format_frame_diff_json(diff, scene)["shading"]["worst"]["command"], command);
  EXPECT_NE(command.find("--precision fp16 --pixel " + std::to_string(shading.worst_x) + "," +
                         std::to_string(shading.worst_y)),
            std::string::npos)
      << command;

  // The fragment at that pixel is the colour the report gives for glint.
  const TraceResult traced = trace_pixel(loaded, scene, ImagePixel{shading.worst_x, shading.worst_y}, "");
  ASSERT_EQ(traced.reports.size(), 1u);
  const NamedValue& color = traced.reports[0].outputs.at(0);
  ASSERT_EQ(color.name, "gl_FragColor");
  for (int c = 0; c < 4; ++c) {
    const float value = std::clamp(color.values[c].f, 0.0f, 1.0f);
    EXPECT_EQ(static_cast<int>(std::nearbyint(value * 255.0f)), shading.worst_glint.rgba[c]) << c;
  }
}

}  // namespace
}  // namespace glint
