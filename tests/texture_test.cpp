// Texture sampling (interp/texture.h), the texture ops through the executor,
// and scene textures (runtime/texture.h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "frontend/frontend.h"
#include "interp/executor.h"
#include "interp/texture.h"
#include "runtime/pipeline/render.h"
#include "runtime/scene.h"
#include "runtime/threejs/texture.h"
#include "runtime/threejs/uniforms.h"
#include "runtime/threejs/scene_loader.h"
#include "runtime/image.h"
#include "tests/test_support.h"

namespace glint {
namespace {

TextureLevel level_of(int width, int height, std::vector<float> reds) {
  TextureLevel level;
  level.width = width;
  level.height = height;
  for (float red : reds) level.texels.push_back({red, 0.0f, 0.0f, 1.0f});
  return level;
}

TextureUnit unit_of(TextureLevel level, TextureFilter filter, TextureWrap wrap) {
  TextureUnit unit;
  unit.faces[0].push_back(std::move(level));
  unit.min_filter = unit.mag_filter = filter;
  unit.wrap_s = unit.wrap_t = wrap;
  return unit;
}

TEST(TextureSampling, NearestPicksTheTexelUnderTheCoordinateForEachWrap) {
  TextureUnit unit = unit_of(level_of(4, 1, {0.0f, 0.25f, 0.5f, 1.0f}), TextureFilter::Nearest, TextureWrap::Repeat);
  EXPECT_FLOAT_EQ(sample_2d(unit, 0.3f, 0.5f, 0.0f).r, 0.25f);
  EXPECT_FLOAT_EQ(sample_2d(unit, 1.3f, 0.5f, 0.0f).r, 0.25f);   // repeat: 0.3
  EXPECT_FLOAT_EQ(sample_2d(unit, -0.1f, 0.5f, 0.0f).r, 1.0f);   // repeat: 0.9
  unit.wrap_s = TextureWrap::ClampToEdge;
  EXPECT_FLOAT_EQ(sample_2d(unit, 1.3f, 0.5f, 0.0f).r, 1.0f);
  EXPECT_FLOAT_EQ(sample_2d(unit, -5.0f, 0.5f, 0.0f).r, 0.0f);
  unit.wrap_s = TextureWrap::MirroredRepeat;
  EXPECT_FLOAT_EQ(sample_2d(unit, 1.3f, 0.5f, 0.0f).r, 0.5f);    // mirrored: 0.7
  EXPECT_FLOAT_EQ(sample_2d(unit, 2.3f, 0.5f, 0.0f).r, 0.25f);   // even interval: 0.3
}

TEST(TextureSampling, LinearWeighsTheNeighboursOfTheShiftedCoordinate) {
  TextureUnit unit = unit_of(level_of(2, 1, {0.0f, 1.0f}), TextureFilter::Linear, TextureWrap::ClampToEdge);
  EXPECT_FLOAT_EQ(sample_2d(unit, 0.25f, 0.5f, 0.0f).r, 0.0f);   // texel 0's centre
  EXPECT_FLOAT_EQ(sample_2d(unit, 0.5f, 0.5f, 0.0f).r, 0.5f);
  EXPECT_FLOAT_EQ(sample_2d(unit, 0.625f, 0.5f, 0.0f).r, 0.75f);
  EXPECT_FLOAT_EQ(sample_2d(unit, 0.0f, 0.5f, 0.0f).r, 0.0f);    // clamped at the edge
  unit.wrap_s = TextureWrap::Repeat;
  EXPECT_FLOAT_EQ(sample_2d(unit, 0.0f, 0.5f, 0.0f).r, 0.5f);    // wraps to texel 1
}

TEST(TextureSampling, MipmapsAreBoxFilteredDownToOneTexel) {
  std::vector<TextureLevel> levels = build_mipmaps(level_of(4, 2, {0, 1, 2, 3, 4, 5, 6, 7}));
  ASSERT_EQ(levels.size(), 3u);
  EXPECT_EQ(levels[1].width, 2);
  EXPECT_EQ(levels[1].height, 1);
  EXPECT_FLOAT_EQ(levels[1].at(0, 0).r, 2.5f);  // (0 + 1 + 4 + 5) / 4
  EXPECT_FLOAT_EQ(levels[1].at(1, 0).r, 4.5f);
  EXPECT_EQ(levels[2].width, 1);
  EXPECT_FLOAT_EQ(levels[2].at(0, 0).r, 3.5f);
}

TextureUnit three_level_unit(TextureFilter min_filter) {
  TextureUnit unit;
  unit.faces[0] = {level_of(4, 4, std::vector<float>(16, 0.0f)), level_of(2, 2, std::vector<float>(4, 1.0f)),
                   level_of(1, 1, {0.5f})};
  unit.min_filter = min_filter;
  unit.mag_filter = TextureFilter::Nearest;
  return unit;
}

TEST(TextureSampling, LevelOfDetailSelectsMipmapLevelsAsGlEs2Says) {
  TextureUnit nearest = three_level_unit(TextureFilter::NearestMipmapNearest);
  EXPECT_FLOAT_EQ(sample_2d(nearest, 0.5f, 0.5f, -1.0f).r, 0.0f);  // magnified
  EXPECT_FLOAT_EQ(sample_2d(nearest, 0.5f, 0.5f, 0.4f).r, 0.0f);
  EXPECT_FLOAT_EQ(sample_2d(nearest, 0.5f, 0.5f, 0.6f).r, 1.0f);   // ceil(1.1) - 1 = 1
  EXPECT_FLOAT_EQ(sample_2d(nearest, 0.5f, 0.5f, 1.6f).r, 0.5f);
  EXPECT_FLOAT_EQ(sample_2d(nearest, 0.5f, 0.5f, 9.0f).r, 0.5f);   // clamped to the last level
  TextureUnit linear = three_level_unit(TextureFilter::NearestMipmapLinear);
  EXPECT_FLOAT_EQ(sample_2d(linear, 0.5f, 0.5f, 0.25f).r, 0.25f);
  EXPECT_FLOAT_EQ(sample_2d(linear, 0.5f, 0.5f, 1.5f).r, 0.75f);
  EXPECT_FLOAT_EQ(level_of_detail(4.0f, 0.0f, 0.0f, 2.0f), 2.0f);
  EXPECT_FLOAT_EQ(level_of_detail(3.0f, 4.0f, 1.0f, 1.0f), std::log2(5.0f));
}

TEST(TextureSampling, IncompleteTexturesSampleOpaqueBlack) {
  TextureUnit missing = three_level_unit(TextureFilter::LinearMipmapLinear);
  missing.faces[0].pop_back();  // no 1×1 level
  EXPECT_FALSE(missing.complete());
  EXPECT_FLOAT_EQ(sample_2d(missing, 0.5f, 0.5f, 0.0f).a, 1.0f);
  TextureUnit odd = unit_of(level_of(3, 1, {1, 1, 1}), TextureFilter::Nearest, TextureWrap::Repeat);
  EXPECT_FALSE(odd.complete());  // non-power-of-two with REPEAT
  EXPECT_FLOAT_EQ(sample_2d(odd, 0.5f, 0.5f, 0.0f).r, 0.0f);
  odd.wrap_s = odd.wrap_t = TextureWrap::ClampToEdge;
  EXPECT_FLOAT_EQ(sample_2d(odd, 0.5f, 0.5f, 0.0f).r, 1.0f);
}

TEST(TextureSampling, CubeFacesFollowTable321) {
  struct Case { float x, y, z; int face; float s, t; };
  const Case cases[] = {
      {1.0f, 0.5f, -0.5f, 0, 0.75f, 0.25f},   // +X: sc = -rz, tc = -ry
      {-1.0f, 0.5f, -0.5f, 1, 0.25f, 0.25f},  // -X: sc = rz, tc = -ry
      {0.5f, 1.0f, -0.5f, 2, 0.75f, 0.25f},   // +Y: sc = rx, tc = rz
      {0.5f, -1.0f, -0.5f, 3, 0.75f, 0.75f},  // -Y: sc = rx, tc = -rz
      {0.5f, 0.5f, 1.0f, 4, 0.75f, 0.25f},    // +Z: sc = rx, tc = -ry
      {0.5f, 0.5f, -1.0f, 5, 0.25f, 0.25f},   // -Z: sc = -rx, tc = -ry
  };
  for (const Case& c : cases) {
    CubeFaceCoordinate got = select_cube_face(c.x, c.y, c.z);
    EXPECT_EQ(got.face, c.face) << c.x << "," << c.y << "," << c.z;
    EXPECT_FLOAT_EQ(got.s, c.s) << "face " << c.face;
    EXPECT_FLOAT_EQ(got.t, c.t) << "face " << c.face;
  }
}

// Compiles a pair and returns it, failing the test on errors.
CompiledPair compile(const std::string& vertex, const std::string& fragment) {
  CompiledPair compiled = testing_support::compile_sources(vertex, fragment, /*raw=*/true);
  EXPECT_TRUE(compiled.ok()) << testing_support::diagnostics_text(compiled);
  return compiled;
}

// Runs one fragment quad at (0.5, 0.5) with `map` on unit 0 (and `cube` on
// unit 1 when given) and returns lane 0's gl_FragColor.
Texel run_fragment(const Program& program, const TextureUnits& units) {
  Executor executor(program);
  for (int lane = 0; lane < 4 && program.builtins.frag_coord != kNoRegister; ++lane) {
    executor.lanes(program.builtins.frag_coord)[lane].f = 0.5f + static_cast<float>(lane % 2);
    executor.lanes(program.builtins.frag_coord + 1)[lane].f = 0.5f + static_cast<float>(lane / 2);
  }
  int unit = 0;
  for (const Variable& uniform : program.uniforms) {
    if (uniform.type.is_sampler() && uniform.first_register != kNoRegister) {
      executor.broadcast(uniform.first_register, Scalar{.i = unit});
    }
    if (uniform.type.is_sampler()) ++unit;
  }
  ExecutionOptions options;
  options.textures = units;
  ExecutionError error = executor.run(0xF, options);
  EXPECT_FALSE(error.failed()) << error.message;
  const Scalar* color = executor.lanes(program.builtins.frag_color);
  return {color[0].f, executor.lanes(program.builtins.frag_color + 1)[0].f,
          executor.lanes(program.builtins.frag_color + 2)[0].f, executor.lanes(program.builtins.frag_color + 3)[0].f};
}

const char* kVertex = "attribute vec4 position; void main() { gl_Position = position; }";

TEST(TextureOps, FragmentLodComesFromTheQuadAndTheBias) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float; uniform sampler2D map; uniform samplerCube sky;\n"
                                  "void main() {\n"
                                  "  vec2 fine = gl_FragCoord.xy / 4.0;\n"   // one texel a pixel: lambda 0
                                  "  vec2 coarse = gl_FragCoord.xy / 2.0;\n" // two texels a pixel: lambda 1
                                  "  float biased = texture2D(map, fine, 1.0).r;\n"
                                  "  float projected = texture2DProj(map, vec4(coarse * 2.0, 7.0, 2.0)).r;\n"
                                  "  gl_FragColor = vec4(texture2D(map, fine).r, texture2D(map, coarse).r,\n"
                                  "                      biased + projected, textureCube(sky, vec3(0.2, 0.1, -1.0)).g);\n"
                                  "}\n");
  if (!compiled.ok()) return;
  auto map = std::make_shared<TextureUnit>(three_level_unit(TextureFilter::NearestMipmapNearest));
  auto sky = std::make_shared<TextureUnit>();
  sky->cube = true;
  sky->min_filter = sky->mag_filter = TextureFilter::Nearest;
  for (int face = 0; face < 6; ++face) {
    TextureLevel level = level_of(1, 1, {0.0f});
    level.texels[0].g = static_cast<float>(face) / 10.0f;
    sky->faces[face].push_back(level);
  }
  Texel color = run_fragment(compiled.fragment, {map, sky});
  EXPECT_FLOAT_EQ(color.r, 0.0f);
  EXPECT_FLOAT_EQ(color.g, 1.0f);
  EXPECT_FLOAT_EQ(color.b, 2.0f);
  EXPECT_FLOAT_EQ(color.a, 0.5f);  // face 5, -Z
  // An unbound unit samples as (0, 0, 0, 1).
  Texel unbound = run_fragment(compiled.fragment, {});
  EXPECT_FLOAT_EQ(unbound.g, 0.0f);
}

TEST(TextureOps, VertexLookupsUseLevelZeroOrTheGivenLod) {
  CompiledPair compiled = compile(
      "uniform sampler2D map; void main() {\n"
      "  gl_Position = vec4(texture2D(map, vec2(0.5)).r, texture2DLod(map, vec2(0.5), 1.0).r,\n"
      "                     texture2DProjLod(map, vec3(1.0, 1.0, 2.0), 2.0).r, 1.0);\n"
      "}\n",
      "precision mediump float; void main() { gl_FragColor = vec4(1.0); }");
  if (!compiled.ok()) return;
  const Program& program = compiled.vertex;
  Executor executor(program);
  const Variable* map = program.find_uniform("map");
  ASSERT_NE(map, nullptr);
  executor.broadcast(map->first_register, Scalar{.i = 0});
  ExecutionOptions options;
  options.textures = {std::make_shared<TextureUnit>(three_level_unit(TextureFilter::NearestMipmapNearest))};
  ASSERT_FALSE(executor.run(1, options).failed());
  EXPECT_FLOAT_EQ(executor.lanes(program.builtins.position)[0].f, 0.0f);
  EXPECT_FLOAT_EQ(executor.lanes(program.builtins.position + 1)[0].f, 1.0f);
  EXPECT_FLOAT_EQ(executor.lanes(program.builtins.position + 2)[0].f, 0.5f);
}

// RFC 4648 base64, to build a data URL in the test.
std::string encode_base64(const std::vector<uint8_t>& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t chunk = bytes[i] << 16;
    if (i + 1 < bytes.size()) chunk |= bytes[i + 1] << 8;
    if (i + 2 < bytes.size()) chunk |= bytes[i + 2];
    text += alphabet[(chunk >> 18) & 63];
    text += alphabet[(chunk >> 12) & 63];
    text += i + 1 < bytes.size() ? alphabet[(chunk >> 6) & 63] : '=';
    text += i + 2 < bytes.size() ? alphabet[chunk & 63] : '=';
  }
  return text;
}

TEST(SceneTextures, Base64DecodesAndRejectsBadCharacters) {
  std::vector<uint8_t> bytes = decode_base64("aGVsbG8=");
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), "hello");
  EXPECT_THROW(decode_base64("a*b"), std::runtime_error);
}

TEST(SceneTextures, PngDataUrlsAreFlippedAndDataTexturesAreNot) {
  // A 2×2 PNG: top row red, bottom row green.
  const std::string path = std::string(GLINT_BINARY_DIR) + "/texture_test_2x2.png";
  write_png(path, 2, 2, {255, 0, 0, 255, 255, 0, 0, 255, 0, 255, 0, 255, 0, 255, 0, 255});
  std::ifstream file(path, std::ios::binary);
  std::vector<uint8_t> png((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  nlohmann::json root = {
      {"images",
       {{{"uuid", "png"}, {"url", "data:image/png;base64," + encode_base64(png)}},
        {{"uuid", "data"}, {"url", {{"width", 2}, {"height", 1}, {"data", {10, 20, 30, 255, 40, 50, 60, 255}}}}}}},
      {"textures",
       {{{"uuid", "t1"}, {"image", "png"}, {"minFilter", 1003}, {"magFilter", 1003}},
        {{"uuid", "t2"}, {"image", "data"}, {"wrap", {1000, 1002}}, {"minFilter", 1008}}}}};
  std::vector<std::string> warnings;
  std::vector<std::shared_ptr<Texture>> textures = load_textures_json(root, "", warnings);
  ASSERT_EQ(textures.size(), 2u);
  const TextureLevel& flipped = textures[0]->unit->levels()[0];
  EXPECT_FLOAT_EQ(flipped.at(0, 0).g, 1.0f);  // flipY: the image's bottom row is at t = 0
  EXPECT_FLOAT_EQ(flipped.at(0, 1).r, 1.0f);
  const TextureUnit& data = *textures[1]->unit;
  EXPECT_EQ(data.levels().size(), 2u);  // mipmaps generated for LINEAR_MIPMAP_LINEAR
  EXPECT_NEAR(data.levels()[0].at(1, 0).b, 60.0f / 255.0f, 1e-6);
  EXPECT_EQ(data.wrap_s, TextureWrap::Repeat);
  EXPECT_EQ(data.wrap_t, TextureWrap::MirroredRepeat);
  EXPECT_TRUE(data.complete());
  nlohmann::json bad = {{"images", {{{"uuid", "x"}, {"url", "data:image/png;base64,AAAA"}}}}};
  EXPECT_THROW(load_textures_json(bad, "", warnings), SceneError);
}

TEST(SceneTextures, SamplerUniformsGetUnitsAndTheirTextures) {
  CompiledPair compiled = compile(kVertex,
                                  "precision mediump float; uniform sampler2D first; uniform sampler2D second;\n"
                                  "void main() { gl_FragColor = texture2D(second, vec2(0.5)) + texture2D(first, vec2(0.5)); }\n");
  if (!compiled.ok()) return;
  auto texture = std::make_shared<Texture>();
  texture->uuid = "tex-uuid";
  texture->unit = std::make_shared<TextureUnit>(
      unit_of(level_of(1, 1, {0.25f}), TextureFilter::Nearest, TextureWrap::ClampToEdge));
  auto material = std::make_shared<Material>();
  material->uniforms = {{"second", {{"value", "tex-uuid"}}}, {"first", {{"value", "missing"}}}};
  attach_textures({texture}, {material});
  ASSERT_EQ(material->textures.count("second"), 1u);
  std::vector<std::string> warnings;
  TextureUnits units = bind_textures(compiled.fragment, *material, warnings);
  ASSERT_EQ(units.size(), 2u);
  EXPECT_EQ(units[0], nullptr);
  EXPECT_EQ(units[1], texture->unit);
  EXPECT_EQ(warnings.size(), 1u);  // 'first' has no texture
  std::vector<UniformAssignment> assignments =
      resolve_uniforms(compiled.fragment, *material, MeshTransforms{}, warnings);
  const Variable* second = compiled.fragment.find_uniform("second");
  bool found = false;
  for (const UniformAssignment& assignment : assignments) {
    if (assignment.reg == second->first_register) {
      EXPECT_EQ(assignment.value.i, 1);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  Texel color = run_fragment(compiled.fragment, units);
  EXPECT_FLOAT_EQ(color.r, 0.25f);  // first samples (0, 0, 0, 1), second 0.25
  EXPECT_FLOAT_EQ(color.a, 2.0f);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(TextureRender, ADataTextureOnAFullScreenQuadShowsItsTexels) {
  CompiledPair compiled = compile(
      "attribute vec4 position; varying vec2 uv;\n"
      "void main() { uv = position.xy * 0.5 + 0.5; gl_Position = position; }\n",
      "precision mediump float; uniform sampler2D map; varying vec2 uv;\n"
      "void main() { gl_FragColor = texture2D(map, uv); }\n");
  if (!compiled.ok()) return;
  // GL row 0 (t = 0, the bottom): red, green; row 1: blue, white.
  nlohmann::json root = {
      {"images", {{{"uuid", "i"}, {"url", {{"width", 2}, {"height", 2},
                                          {"data", {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255}}}}}}},
      {"textures", {{{"uuid", "t"}, {"image", "i"}, {"minFilter", 1003}, {"magFilter", 1003}}}}};
  std::vector<std::string> warnings;
  Scene scene;
  scene.textures = load_textures_json(root, "", warnings);
  auto geometry = std::make_shared<Geometry>();
  geometry->type = "BufferGeometry";
  geometry->vertex_count = 4;
  geometry->attributes.push_back({"position", 4, {-1, -1, 0, 1, 1, -1, 0, 1, -1, 1, 0, 1, 1, 1, 0, 1}});
  geometry->index = {0, 1, 2, 2, 1, 3};
  auto material = std::make_shared<Material>();
  material->type = "RawShaderMaterial";
  material->raw = true;
  material->side = Side::Double;
  material->uniforms = {{"map", {{"value", "t"}}}};
  attach_textures(scene.textures, {material});
  scene.geometries.push_back(geometry);
  scene.materials.push_back(material);
  Mesh mesh;
  mesh.geometry = geometry;
  mesh.material = material;
  scene.meshes.push_back(mesh);
  scene.cameras.push_back(Camera{});
  RenderOptions options;
  options.width = options.height = 4;
  RenderResult result = render(scene, scene.cameras[0], {MeshPrograms{&compiled.vertex, &compiled.fragment}}, options);
  ASSERT_FALSE(result.error.failed()) << result.error.message;
  auto pixel = [&](int x, int row) { return &result.frame.color[(static_cast<size_t>(row) * 4 + x) * 4]; };
  // Framebuffer row 0 is the top of the image, where t is near 1.
  EXPECT_FLOAT_EQ(pixel(0, 0)[2], 1.0f);  // blue
  EXPECT_FLOAT_EQ(pixel(0, 0)[0], 0.0f);
  EXPECT_FLOAT_EQ(pixel(3, 0)[1], 1.0f);  // white
  EXPECT_FLOAT_EQ(pixel(3, 0)[0], 1.0f);
  EXPECT_FLOAT_EQ(pixel(0, 3)[0], 1.0f);  // red
  EXPECT_FLOAT_EQ(pixel(0, 3)[1], 0.0f);
  EXPECT_FLOAT_EQ(pixel(3, 3)[1], 1.0f);  // green
  EXPECT_FLOAT_EQ(pixel(3, 3)[2], 0.0f);
}

}  // namespace
}  // namespace glint
