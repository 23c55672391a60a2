// The debugger's recordings of an invocation the step budget stopped.
#include <gtest/gtest.h>

#include <filesystem>

#include "tools/debug/recording.h"

namespace {

using namespace glint;

const std::filesystem::path kDataDir = std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "data" / "debug";

TEST(DebugRecording, ABudgetStopKeepsEveryWholeStep) {
  SceneOptions scene;
  scene.input = (kDataDir / "endless_loop.html").string();
  scene.size = "64x64";
  scene.step_budget = 2000;
  LoadedScene loaded = load_scene_input(scene);
  ASSERT_TRUE(loaded.ok());
  const Recording recording = record_fragment(loaded, scene, ImagePixel{40, 30}, -1);
  EXPECT_TRUE(recording.draw_stopped);
  ASSERT_TRUE(recording.stop.stopped);
  EXPECT_EQ(recording.stop.budget, 2000u);
  EXPECT_EQ(recording.stop.where.line, 29u);
  ASSERT_FALSE(recording.stop.step.loop_iterations.empty());
  EXPECT_GT(recording.stop.step.loop_iterations.back(), 10u);
  // The statement it stopped in is not part of the recording, so no value is half made.
  EXPECT_TRUE(recording.stop.step.writes.empty());
  EXPECT_EQ(recording.quad_cursors.size(), recording.trace.steps.size() + 1);
  uint32_t instructions = 0;
  for (const TraceStep& step : recording.trace.steps) instructions += step.instructions;
  EXPECT_LE(instructions, 2000u);
}

}  // namespace
