// The command-line spellings of options the tools share: -q, the scene, and
// the diff's modes and first-divergence search.
#include <map>

#include "cli/commands.h"

namespace glint {

void add_quiet_flag(CLI::App& command, bool& quiet) {
  command.add_flag("-q,--quiet", quiet, "print nothing but errors and the command's own output");
}

void add_scene_options(CLI::App& command, SceneOptions& options) {
  add_quiet_flag(command, options.quiet);
  command.add_option("scene", options.input,
                     "SCENE.json (three.js scene.toJSON()), or PAGE.html[#VERT_ID,FRAG_ID] drawn on the lecture "
                     "scene; none: the lecture scene");
  command.add_option("--vertex", options.vertex_override, "vertex shader for every mesh: FILE.vert or PAGE.html#ID");
  command.add_option("--fragment", options.fragment_override,
                     "fragment shader for every mesh: FILE.frag or PAGE.html#ID");
  command.add_option("--size", options.size, "image size WIDTHxHEIGHT")->capture_default_str();
  command.add_option("--frame", options.frame, "animation frame of the lecture scene (rotation 0.01 rad a frame)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000000));
  command.add_option("--camera", options.camera, "camera by name or index (default: the scene's first)");
  command.add_option("--light-position", options.light_position,
                     "X,Y,Z: the lecture scene's light elsewhere (default 5,5,5), as an assignment's scene puts it");
  command.add_option("--camera-position", options.camera_position,
                     "X,Y,Z: the lecture scene's camera elsewhere (default 0,0,5); also sets the uniforms "
                     "camera_position and eye_position, as glint grade does");
  command.add_option("--geometry", options.geometry,
                     "the lecture scene's mesh: torus_knot[:TUBULAR,RADIAL] (default 100,20) or sphere[:WIDTH,HEIGHT]");
  command.add_option("--step-budget", options.step_budget,
                     "instructions a batch of invocations may run before it is stopped as endless")
      ->capture_default_str()
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 50));
  const std::map<std::string, FloatModel> models{
      {"fp32", FloatModel::Fp32}, {"fp64", FloatModel::Fp64}, {"fp16", FloatModel::MediumpAsFp16}};
  command.add_option("--precision", options.float_model,
                     "interpreter arithmetic: fp32 (as drivers, default), fp64 (reference), fp16 (mediump and "
                     "lowp rounded to half, as mobile GPUs)")
      // CheckedTransformer would print the enum's values, which have no text.
      ->transform(CLI::Validator(
          [models](std::string& text) -> std::string {
            const auto model = models.find(text);
            if (model == models.end()) return text + " not in {fp32,fp64,fp16}";
            text = std::to_string(static_cast<int>(model->second));
            return "";
          },
          "fp32|fp64|fp16"))
      ->option_text("fp32|fp64|fp16");
}

void add_stress_case_option(CLI::App& command, SceneOptions& options) {
  command.add_option("--stress", options.stress_case,
                     "draw the scene as glint check --stress's case CASE (e.g. grazing-view-lit), as a stress "
                     "finding's command gives it")
      ->option_text("CASE");
}

void add_first_divergence_options(CLI::App& command, FirstDivergenceOptions& options) {
  command.add_flag("--first-divergence", options.enabled,
                   "follow the worst pixel back to the first fragment-shader statement whose value differs from "
                   "the driver's (probes the driver through a float target)");
  command.add_option("--divergence-relative", options.tolerance.relative,
                     "with --first-divergence: relative difference two values may have and still agree")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  command.add_option("--divergence-ulps", options.tolerance.ulps,
                     "with --first-divergence: units in the last place two values may differ and still agree")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 20));
  command.add_option("--divergence-linear-probes", options.linear_probes,
                     "with --first-divergence: statement values compared one by one, in execution order, before "
                     "the search bisects the rest")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 20));
  command.add_option("--divergence-pixel", options.pixel,
                     "with --first-divergence: X,Y (image coordinates, top left) instead of the worst pixel");
  command.add_option("--divergence-float-model", options.float_model,
                     "with --first-divergence, a test hook: glint's traced re-run uses this float model")
      ->check(CLI::IsMember({"fp32", "fp64", "mediump-fp16"}));
}

void add_diff_modes_options(CLI::App& diff, DiffModesOptions& options) {
  diff.add_flag("--modes", options.enabled,
                "compare the interpreter in fp32, fp64 and fp16 and both Mesa drivers: frame time and error "
                "against the fp64 image and against llvmpipe");
  diff.add_option("--plot", options.plot, "with --modes: write a PNG chart of error against frame time");
  diff.add_option("--modes-driver-frame", options.driver_frame_file)->group("");
}

}  // namespace glint
