// The invocation module (tools/invocation/): image pixels in and out, the
// fragments a pixel shows, and replays that start from the draw's own state
// and end at the draw's own values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "interp/trace.h"
#include "tools/invocation/invocation.h"

namespace glint {
namespace {

const std::string kPhongPage = std::string(GLINT_SOURCE_DIR) + "/samples/w06_task2_phong.html#phong.vert,phong_phong.frag";

LoadedScene load(SceneOptions& scene) {
  LoadedScene loaded = load_scene_input(scene);
  EXPECT_TRUE(loaded.ok());
  return loaded;
}

TEST(Invocation, PixelsParseInImageCoordinatesAndStayInsideTheImage) {
  SceneOptions scene;
  scene.width = 300;
  scene.height = 200;
  const ImagePixel pixel = parse_image_pixel("299,0", scene, "--pixel");
  EXPECT_EQ(pixel.x, 299);
  EXPECT_EQ(pixel.y, 0);
  EXPECT_EQ(window_row(0, 200), 199);
  EXPECT_EQ(image_row(window_row(37, 200), 200), 37);
  for (const char* bad : {"300,0", "0,200", "-1,5", "5", "5,", ",5", "a,b", "1.5,2", "9999999999,1", ""}) {
    EXPECT_THROW(parse_image_pixel(bad, scene, "--pixel"), UsageError) << bad;
  }
  try {
    parse_image_pixel("300,10", scene, "--pixel");
  } catch (const UsageError& error) {
    EXPECT_NE(std::string(error.what()).find("outside the 300x200 image"), std::string::npos) << error.what();
  }
}

// The fragment probed at an image pixel is the one the PNG shows there: its
// quad lane sits on the GL row of that image row, and replaying it from the
// captured state gives the very colour the draw wrote.
TEST(Invocation, TheReplayedFragmentIsTheOneTheImageShowsWithTheDrawsValues) {
  SceneOptions scene;
  scene.input = kPhongPage;
  scene.size = "120x90";
  LoadedScene loaded = load(scene);
  int checked = 0;
  for (int y = 5; y < scene.height; y += 17) {
    for (int x = 3; x < scene.width; x += 13) {
      const PixelFragments probed = probe_pixel(loaded, scene, ImagePixel{x, y});
      if (probed.visible < 0) continue;
      const ProbedFragment& fragment = probed.fragments[static_cast<size_t>(probed.visible)];
      ASSERT_FALSE(fragment.start_registers.empty());
      EXPECT_EQ(quad_lane_x(fragment.quad, fragment.lane), x);
      EXPECT_EQ(quad_lane_y(fragment.quad, fragment.lane), window_row(y, scene.height));

      const Program& program = *loaded.programs[fragment.mesh].fragment;
      FragmentReplay replay(fragment, program);
      TraceRecorder recorder(replay.executor(), fragment.lane);
      ASSERT_FALSE(replay.run(&recorder).failed());
      // The recorder made before the run saw the draw's start state, not zeros.
      const Variable* normal = program.find_varying("normal_vector");
      ASSERT_NE(normal, nullptr);
      const std::vector<Scalar>& start = recorder.trace().initial;
      const float length = std::hypot(start[normal->first_register].f, start[normal->first_register + 1].f,
                                      start[normal->first_register + 2].f);
      EXPECT_GT(length, 0.1f) << "pixel " << x << "," << y;
      const std::vector<Scalar> end = lane_registers(replay.executor(), fragment.lane);
      for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(std::memcmp(&end[program.builtins.frag_color + c].f, &fragment.color[c], sizeof(float)), 0);
        const float shown = probed.render.frame.color[(static_cast<size_t>(y) * scene.width + x) * 4 + c];
        EXPECT_EQ(shown, std::clamp(fragment.color[c], 0.0f, 1.0f)) << "pixel " << x << "," << y;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

TEST(Invocation, LayersAreChosenByNumberOrTriangleAndMissingOnesNamed) {
  SceneOptions scene;
  scene.input = kPhongPage;
  scene.size = "200x200";
  LoadedScene loaded = load(scene);
  // The knot covers itself near the middle: find a pixel with two fragments.
  PixelFragments layered;
  for (int x = 60; x < 140 && layered.fragments.size() < 2; x += 3) {
    layered = probe_pixel(loaded, scene, ImagePixel{x, 100});
  }
  ASSERT_GE(layered.fragments.size(), 2u);
  for (size_t i = 0; i < layered.fragments.size(); ++i) {
    const ProbedFragment& fragment = layered.fragments[i];
    EXPECT_EQ(layer_of_triangle(layered, fragment.mesh, fragment.triangle), static_cast<int>(i));
    EXPECT_EQ(layered.choose_layer(static_cast<int>(i)), static_cast<int>(i));
  }
  EXPECT_EQ(layered.choose_layer(-1), layered.visible);
  EXPECT_EQ(layer_of_triangle(layered, 0, 0xffffffu), -1);
  try {
    layered.choose_layer(static_cast<int>(layered.fragments.size()));
    FAIL() << "a missing layer was accepted";
  } catch (const UsageError& error) {
    const std::string expected = "(layers 0.." + std::to_string(layered.fragments.size() - 1) + ")";
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
  const PixelFragments background = probe_pixel(loaded, scene, ImagePixel{0, 0});
  EXPECT_TRUE(background.fragments.empty());
  EXPECT_THROW(background.choose_layer(-1), UsageError);
}

// A vertex replayed in its batch gives the gl_Position the vertex stage kept.
TEST(Invocation, AReplayedVertexGivesTheVertexStagesPosition) {
  SceneOptions scene;
  scene.input = kPhongPage;
  scene.size = "64x64";
  LoadedScene loaded = load(scene);
  const size_t mesh = choose_mesh(loaded, "");
  const RenderOptions options = loaded.render_options(scene);
  const MeshVertices vertices = shade_mesh_vertices(loaded, mesh, options);
  ASSERT_FALSE(vertices.error.failed());
  const Program& program = *loaded.programs[mesh].vertex;
  for (uint32_t vertex : {0u, 77u, 1999u}) {
    const VertexBatch batch = vertex_batch(loaded, vertices, vertex);
    VertexReplay replay(loaded, vertices, batch);
    ASSERT_FALSE(replay.run(nullptr, options.execution).failed());
    const std::vector<Scalar> end = lane_registers(replay.executor(), batch.lane);
    const glm::vec4 kept = vertices.shaded.positions[vertices.shaded.slot_of(vertex)];
    for (int c = 0; c < 4; ++c) EXPECT_EQ(end[program.builtins.position + c].f, kept[c]) << vertex;
  }
  EXPECT_THROW(vertex_batch(loaded, vertices, 1u << 30), UsageError);
  EXPECT_THROW(choose_mesh(loaded, "no such mesh"), UsageError);
}

TEST(Invocation, CommandsSpellEveryOptionThatChangesTheFrame) {
  SceneOptions scene;
  scene.input = "my page.html#a.vert,b.frag";
  scene.width = 320;
  scene.height = 240;
  scene.frame = 12;
  scene.float_model = FloatModel::Fp64;
  EXPECT_EQ(debug_pixel_command(scene, ImagePixel{4, 5}, 1),
            "glint debug 'my page.html#a.vert,b.frag' --size 320x240 --frame 12 --precision fp64 --pixel 4,5 "
            "--layer 1");
  EXPECT_EQ(trace_vertex_command(scene, 9, 2),
            "glint trace 'my page.html#a.vert,b.frag' --size 320x240 --frame 12 --precision fp64 --vertex-index 9 "
            "--mesh 2");
}

}  // namespace
}  // namespace glint
