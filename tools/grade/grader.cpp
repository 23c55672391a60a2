#include "tools/grade/grader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "frontend/static_checks.h"
#include "runtime/compare.h"
#include "runtime/image.h"
#include "tools/grade/function_check.h"
#include "tools/grade/function_listings.h"
#include "tools/grade/reflection_check.h"
#include "tools/grade/scene_probes.h"
#include "tools/invocation/invocation.h"
#include "tools/scene/lecture_options.h"
#include "tools/scene/scene_input.h"

namespace glint::grade {

namespace {

namespace fs = std::filesystem;

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f%%", fraction * 100.0);
  return text;
}

std::string fixed(double value, int digits = 2) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::string file_safe(const std::string& text) {
  std::string safe;
  for (char c : text) safe += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return safe;
}

// Mean brightness of covered pixels, to tell a student "too dark" from "wrong shape".
double mean_brightness(const Framebuffer& frame) {
  const std::vector<uint8_t> bytes = frame.rgba8();
  double sum = 0;
  size_t count = 0;
  for (size_t pixel = 0; pixel < frame.covered.size(); ++pixel)
    if (frame.covered[pixel]) {
      sum += (bytes[pixel * 4] + bytes[pixel * 4 + 1] + bytes[pixel * 4 + 2]) / 3.0;
      ++count;
    }
  return count ? sum / double(count) : 0.0;
}

// What a browser refuses, once, in the student's lines: compile and link
// errors, then WebGL 1's limits (Appendix A loops and indexing) and every
// other error glint check reports without running the shaders.
std::string browser_errors(const ShaderPair& pair, const CompiledPair& programs) {
  std::string text;
  for (const StaticFinding& finding : check_static(pair, grading_material(), programs)) {
    if (finding.severity != Diagnostic::Severity::Error) continue;
    text += finding.file + (finding.line ? ":" + std::to_string(finding.line) : "") +
            (finding.line && finding.column ? ":" + std::to_string(finding.column) : "") + ": error: " + finding.message +
            (finding.kind == "compile-error" ? "" : " [" + finding.kind + "]") + "\n";
    if (!finding.hint.empty()) text += "  hint: " + finding.hint + "\n";
  }
  return text;
}

// The first call main makes to a function the same shader defines: where its colour is computed.
uint32_t reflection_call_line(const ShaderSource& source, Stage stage) {
  const FunctionListing listing = listed_functions(source, stage, grading_material());
  for (const FunctionDefinition& main : listing.functions) {
    if (main.name != "main") continue;
    for (const FunctionCall& call : main.calls)
      for (const FunctionDefinition& function : listing.functions)
        if (function.name == call.name) return call.line;
    return main.line;
  }
  return 0;
}

// The scene `spec` with the student's pair, spelled as glint's commands take
// it, so that a pixel the grader names opens in glint debug on the very
// frame it judged.
SceneOptions command_scene(const PairChoice& choice, const SceneSpec& spec, const Limits& limits) {
  SceneOptions scene;
  const ShaderPair& pair = choice.pair;
  auto named = [](const ShaderSource& source) { return is_page(source.file) ? source.file + "#" + source.id : source.file; };
  if (pair.vertex.file == pair.fragment.file && is_page(pair.vertex.file)) {
    scene.input = pair.vertex.file + "#" + pair.vertex.id + "," + pair.fragment.id;
  } else {
    scene.vertex_override = named(pair.vertex);
    scene.fragment_override = named(pair.fragment);
  }
  scene.width = limits.width;
  scene.height = limits.height;
  scene.size = std::to_string(limits.width) + "x" + std::to_string(limits.height);
  scene.frame = spec.frame;
  scene.step_budget = limits.step_budget;
  const LectureVariation lecture;
  if (spec.lecture.light_position != lecture.light_position) scene.light_position = spell_vector(spec.lecture.light_position);
  if (spec.lecture.camera_position) scene.camera_position = spell_vector(*spec.lecture.camera_position);
  scene.geometry = spell_geometry(spec.lecture);
  return scene;
}

// An outcome of `check` that names it, with no score yet.
CheckOutcome named_outcome(const Task& task, const Check& check, size_t index, const std::string& status) {
  CheckOutcome outcome;
  outcome.index = index;
  outcome.task_id = task.id;
  outcome.task_name = task.name;
  outcome.name = check.name;
  outcome.max_score = check.points;
  outcome.visibility = check.visibility;
  outcome.status = status;
  return outcome;
}

}  // namespace

ReferenceFrames::ReferenceFrames(const Assignment& assignment, std::string folder, bool read_files)
    : assignment_(assignment), folder_(std::move(folder)), read_files_(read_files) {}

const ShaderPair& ReferenceFrames::sources(const std::string& reference) {
  auto found = sources_.find(reference);
  if (found != sources_.end()) return found->second;
  return sources_[reference] = load_reference(assignment_.references.at(reference));
}

const Framebuffer& ReferenceFrames::get(const std::string& reference, const std::string& scene) {
  const std::string key = reference + "@" + scene;
  auto found = frames_.find(key);
  if (found != frames_.end()) return found->second;
  const std::string file = folder_.empty() ? "" : (fs::path(folder_) / (file_safe(key) + ".frame")).string();
  Framebuffer frame;
  if (!file.empty() && read_files_ && load_frame(file, frame) && frame.width == assignment_.limits.width &&
      frame.height == assignment_.limits.height)
    return frames_[key] = std::move(frame);
  DrawnFrame drawn = draw_pair(sources(reference), assignment_.scenes.at(scene), assignment_.limits);
  if (!drawn.ok) throw AssignmentError("reference '" + reference + "' cannot be drawn: " + drawn.failure);
  if (!file.empty()) save_frame(file, drawn.frame);
  return frames_[key] = std::move(drawn.frame);
}

void ReferenceFrames::prepare_all() {
  for (const Task& task : assignment_.tasks)
    for (const Check& check : task.checks) {
      if (check.kind != CheckKind::Image && check.kind != CheckKind::DistinctColors) continue;
      for (const std::string& reference : check.references) get(reference, check.scene);
    }
}

struct SubmissionGrader::TaskState {
  PairChoice choice;
  bool compiled = false;
  CompiledPair programs;
  std::string compile_failure;
  std::map<std::string, DrawnFrame> frames;
  std::unique_ptr<ReflectionAnalysis> analysis;
  std::map<std::string, AcceptedAnswer> image_fits;
};

SubmissionGrader::SubmissionGrader(const Assignment& assignment, const Submission& submission,
                                   std::vector<PairChoice> choices, ReferenceFrames& references,
                                   std::string image_folder)
    : assignment_(assignment), submission_(submission), choices_(std::move(choices)), references_(references),
      accepted_(assignment), image_folder_(std::move(image_folder)) {}

SubmissionGrader::~SubmissionGrader() = default;

SubmissionGrader::TaskState& SubmissionGrader::state_of(const Task& task) {
  auto found = states_.find(task.id);
  if (found != states_.end()) return *found->second;
  auto state = std::make_unique<TaskState>();
  for (size_t t = 0; t < assignment_.tasks.size(); ++t)
    if (assignment_.tasks[t].id == task.id && t < choices_.size()) state->choice = choices_[t];
  if (state->choice.found) {
    try {
      state->programs = compile_pair(state->choice.pair, grading_material());
      state->compile_failure = browser_errors(state->choice.pair, state->programs);
      state->compiled = state->programs.ok() && state->compile_failure.empty();
    } catch (const std::exception& error) {
      state->compile_failure = std::string("cannot compile: ") + error.what() + "\n";
    }
  }
  return *(states_[task.id] = std::move(state));
}

const DrawnFrame& SubmissionGrader::student_frame(TaskState& state, const std::string& scene) {
  auto found = state.frames.find(scene);
  if (found != state.frames.end()) return found->second;
  return state.frames[scene] =
             draw_programs(state.programs, state.choice.pair, assignment_.scenes.at(scene), assignment_.limits);
}

void SubmissionGrader::write_images(CheckOutcome& outcome, const Framebuffer& student, const Framebuffer& reference) {
  if (image_folder_.empty()) return;
  std::error_code error;
  fs::create_directories(image_folder_, error);
  const std::string stem = file_safe(outcome.task_id) + "_" + std::to_string(outcome.index);
  const std::pair<const char*, std::vector<uint8_t>> images[] = {
      {"submission", student.rgba8()}, {"reference", reference.rgba8()}, {"difference", heat_map(student, reference)}};
  for (const auto& [caption, bytes] : images) {
    const std::string name = stem + "_" + caption + ".png";
    try {
      write_png((fs::path(image_folder_) / name).string(), student.width, student.height, bytes);
      outcome.images.push_back({caption, "images/" + name});
    } catch (const std::exception&) {
      // A report without a picture is still a report.
    }
  }
}

const ReflectionAnalysis& SubmissionGrader::analysis(const Task& task, const Check& check, TaskState& state) {
  if (!state.analysis) {
    double tolerance = check.function_tolerance;
    for (const Check& other : task.checks)
      if (other.kind == CheckKind::Reflection) tolerance = other.function_tolerance;
    state.analysis = std::make_unique<ReflectionAnalysis>(
        analyse_reflection(state.choice.pair, task, tolerance, assignment_.limits.step_budget));
  }
  return *state.analysis;
}

AcceptedAnswer SubmissionGrader::answer_for(const Task& task, TaskState& state, const std::string& model,
                                            bool per_vertex, bool camera_view, const std::string& scene) {
  AcceptedAnswer answer;
  answer.model = model;
  answer.per_vertex = per_vertex;
  answer.camera_view = camera_view;
  if (model == "toon") return answer;
  const ReflectionAnalysis& found = analysis(task, task.checks.front(), state);
  // The function main calls gives the coefficients; without one they are fitted to the image.
  if (found.ran && found.function.called)
    if (const VariantFit* fit = found.closest_of(model)) {
      answer.coefficients = fit->coefficients;
      answer.full_fresnel = fit->variant.specular == SpecularTerm::CookTorranceFresnel ||
                            fit->variant.specular == SpecularTerm::CookTorranceFresnelMinusOne ||
                            fit->variant.specular == SpecularTerm::CookTorranceFresnelLinear;
      return answer;
    }
  const std::string key = model + "|" + std::to_string(per_vertex) + "|" + std::to_string(camera_view) + "|" + scene;
  auto cached = state.image_fits.find(key);
  if (cached != state.image_fits.end()) return cached->second;
  const DrawnFrame& drawn = student_frame(state, scene);
  if (drawn.ok) fit_to_image(accepted_, drawn.frame, scene, answer);
  return state.image_fits[key] = answer;
}

void SubmissionGrader::reference_image_check(const Check& check, TaskState& state, CheckOutcome& outcome) {
  const DrawnFrame& drawn = student_frame(state, check.scene);
  if (!drawn.ok) {
    outcome.output = "drawing scene '" + check.scene + "' failed: " + drawn.failure;
    return;
  }
  const Framebuffer& student = drawn.frame;
  size_t best = 0;
  double best_within = -1;
  std::vector<FrameComparison> comparisons;
  for (size_t i = 0; i < check.references.size(); ++i) {
    comparisons.push_back(compare_frames(student, references_.get(check.references[i], check.scene), check.tolerance));
    const FrameComparison& comparison = comparisons.back();
    const double within = comparison.coverage.covered_either
                              ? double(comparison.shading.both.within_tolerance) / double(comparison.coverage.covered_either)
                              : 1.0;
    if (within > best_within) {
      best_within = within;
      best = i;
    }
  }
  const Framebuffer& reference = references_.get(check.references[best], check.scene);
  std::string measured = percent(best_within) + " of pixels within " + std::to_string(check.tolerance) + " levels";
  bool passed = check.min_within <= 0 || best_within >= check.min_within;
  if (check.min_within > 0) measured += " (needs " + percent(check.min_within) + ")";
  if (check.min_ssim > 0) {
    const double value = ssim(student, reference);
    measured += ", SSIM " + fixed(value, 3) + " (needs " + fixed(check.min_ssim, 3) + ")";
    passed = passed && value >= check.min_ssim;
  }
  outcome.output = measured;
  if (passed) {
    outcome.score = check.points;
    outcome.status = "passed";
    return;
  }
  write_images(outcome, student, reference);
}

void SubmissionGrader::image_check(const Task& task, const Check& check, TaskState& state, CheckOutcome& outcome) {
  if (task.models.empty()) return reference_image_check(check, state, outcome);
  const DrawnFrame& drawn = student_frame(state, check.scene);
  if (!drawn.ok) {
    outcome.output = "drawing scene '" + check.scene + "' failed: " + drawn.failure;
    return;
  }
  const Framebuffer& student = drawn.frame;
  struct Candidate {
    AcceptedAnswer answer;
    double within = -1;
    FrameComparison comparison;
  };
  // An answer of the shading the task does not name counts only when it
  // beats the named ones' best by more than kOtherShadingMargin (below).
  constexpr double kOtherShadingMargin = 0.003;
  Candidate best, best_other;
  // The named answers first, then the others, each in the task's order, so
  // that each best is the one the candidates in turn give. An answer that
  // could not change a best is neither fitted nor drawn: a named one once
  // every pixel is within tolerance (only a larger share replaces a best),
  // another once the named best is within the margin of every pixel.
  auto could_change_a_best = [&](bool named) {
    return named ? best.within < 1.0 : best.within + kOtherShadingMargin < 1.0;
  };
  for (const bool named_pass : {true, false})
    for (const std::string& model : task.models)
      for (const bool per_vertex : {false, true}) {
        const bool named = task.shading == "either" || (task.shading == "per_vertex") == per_vertex;
        if (named != named_pass) continue;
        for (const std::string& view : task.views) {
          const bool camera = view == "camera";
          if ((model == "lambert" || model == "toon") && camera && task.views.size() > 1) continue;
          if (!could_change_a_best(named)) break;
          const AcceptedAnswer answer = answer_for(task, state, model, per_vertex, camera, check.scene);
          Candidate candidate;
          candidate.answer = answer;
          candidate.comparison = compare_frames(student, *accepted_.frame(answer, check.scene), check.tolerance);
          const uint64_t either = candidate.comparison.coverage.covered_either;
          candidate.within = either ? double(candidate.comparison.shading.both.within_tolerance) / double(either) : 1.0;
          Candidate& slot = named ? best : best_other;
          if (candidate.within > slot.within) slot = candidate;
        }
      }
  const AcceptedDrawer::SharedFrame reference_frame = accepted_.frame(best.answer, check.scene);
  const Framebuffer& reference = *reference_frame;
  std::string measured = "closest accepted answer: " + best.answer.describe() + "; " + percent(best.within) +
                         " of pixels within " + std::to_string(check.tolerance) + " levels";
  bool passed = true;
  if (check.min_within > 0) {
    measured += " (needs " + percent(check.min_within) + ")";
    passed = best.within >= check.min_within;
  }
  if (check.min_ssim > 0) {
    const double value = ssim(student, reference);
    measured += ", SSIM " + fixed(value, 3) + " (needs " + fixed(check.min_ssim, 3) + ")";
    passed = passed && value >= check.min_ssim;
  }
  const double mismatch = best.comparison.coverage.mismatch_fraction;
  if (check.max_coverage_mismatch < 1) {
    measured += ", coverage mismatch " + percent(mismatch) + " (at most " + percent(check.max_coverage_mismatch) + ")";
    passed = passed && mismatch <= check.max_coverage_mismatch;
  }
  // Where the task names the shading, an image the other shading draws (and the named one does not) is not an answer.
  if (best_other.within >= check.min_within && best_other.within > best.within + kOtherShadingMargin) {
    passed = false;
    measured += "; the image is closer to " + best_other.answer.describe() + " (" + percent(best_other.within) +
                " within), which " + task.name + " does not accept";
  }
  outcome.output = measured;
  if (passed) {
    outcome.score = check.points;
    outcome.status = "passed";
    return;
  }
  write_images(outcome, student, reference);
  const ShadingStatistics& shading = best.comparison.shading.both;
  if (best.comparison.coverage.covered_glint == 0) {
    outcome.output += "; nothing was drawn";
  } else if (shading.worst_x >= 0) {
    char text[200];
    std::snprintf(text, sizeof text, "; the largest difference is at pixel (%d, %d): yours (%d, %d, %d), the answer's (%d, %d, %d)",
                  shading.worst_x, shading.worst_y, shading.worst_glint.rgba[0], shading.worst_glint.rgba[1],
                  shading.worst_glint.rgba[2], shading.worst_reference.rgba[0], shading.worst_reference.rgba[1],
                  shading.worst_reference.rgba[2]);
    outcome.output += text;
    PixelNote note;
    note.scene = check.scene;
    note.x = shading.worst_x;
    note.y = shading.worst_y;
    note.what = "largest difference from the closest accepted answer";
    outcome.pixels.push_back(note);
    const double brightness = mean_brightness(student) - mean_brightness(reference);
    if (std::abs(brightness) >= 3)
      outcome.output += "; the object is on average " + fixed(std::abs(brightness), 1) + " levels " +
                        (brightness < 0 ? "darker" : "brighter");
  }
}

void SubmissionGrader::function_check(const Check& check, TaskState& state, CheckOutcome& outcome) {
  const std::vector<FunctionSample> samples = function_samples(check);
  GenericRun student = run_function(state.choice.pair, check, samples, assignment_.limits.step_budget);
  if (!student.ran) {
    outcome.output = student.failure;
    return;
  }
  GenericRun reference =
      run_function(references_.sources(check.references.front()), check, samples, assignment_.limits.step_budget);
  if (!reference.ran) throw AssignmentError("reference function check '" + check.name + "': " + reference.failure);
  const int components = check.return_type == "float" ? 1 : check.return_type == "vec2" ? 2 : check.return_type == "vec3" ? 3 : 4;
  const std::string function = check.function.substr(0, check.function.find('|'));
  size_t wrong = 0, worst = 0, first_extreme = samples.size(), first_undefined = samples.size();
  double worst_error = -1;
  for (size_t s = 0; s < samples.size(); ++s) {
    double error = 0;
    for (int c = 0; c < components; ++c) {
      const double expected = reference.results[s][c], got = student.results[s][c];
      if (!std::isfinite(got) && first_undefined == samples.size()) first_undefined = s;
      error = std::isfinite(got) ? std::max(error, std::abs(got - expected) / std::max(1.0, std::abs(expected))) : 1e30;
    }
    if (error > check.function_tolerance) {
      ++wrong;
      if (!samples[s].label.empty() && first_extreme == samples.size()) first_extreme = s;
    }
    if (error > worst_error) {
      worst_error = error;
      worst = s;
    }
  }
  const std::string count = std::to_string(samples.size()) + " inputs";
  if (wrong == 0) {
    outcome.score = check.points;
    outcome.status = "passed";
    outcome.output = function + " agrees with the reference on all " + count + " (within " + fixed(check.function_tolerance, 4) + ")";
    return;
  }
  const size_t shown = first_extreme < samples.size() ? first_extreme : worst;
  auto as_double = [&](const std::array<float, 4>& value) {
    return std::array<double, 4>{value[0], value[1], value[2], value[3]};
  };
  const std::array<double, 4> expected = as_double(reference.results[shown]), got = as_double(student.results[shown]);
  outcome.output = function + " differs from the reference on " + std::to_string(wrong) + " of " + count + ", e.g. at " +
                   describe_sample(check, samples[shown]) +
                   (samples[shown].label.empty() ? "" : " (" + samples[shown].label + ")") + ": expected " +
                   vector_text(expected.data(), components) + ", got " + vector_text(got.data(), components);
  if (first_undefined < samples.size())
    outcome.output += student.undefined.empty() ? "; the NaN comes from no operation glint check flags"
                                                : "; the NaN comes from " + student.undefined.front();
}

void SubmissionGrader::shading_check(const Task& task, const Check& check, TaskState& state, CheckOutcome& outcome) {
  const ProbedDraw probed = probed_draw(state.programs, state.choice.pair, assignment_.scenes.at(check.scene),
                                        assignment_.limits, {}, nullptr, true);
  if (!probed.drawn.ok) {
    outcome.output = "drawing scene '" + check.scene + "' failed: " + probed.drawn.failure;
    return;
  }
  const double nonlinearity = colour_nonlinearity(probed.fragments);
  if (nonlinearity < 0) {
    outcome.output = "the colour hardly changes over the object on scene '" + check.scene +
                     "', so whether it is computed per vertex cannot be told";
    return;
  }
  const bool per_vertex = nonlinearity < 0.02;
  const bool wanted_per_vertex = check.kind == CheckKind::PerVertex;
  const uint32_t vertex_line = reflection_call_line(state.choice.pair.vertex, Stage::Vertex);
  const uint32_t fragment_line = reflection_call_line(state.choice.pair.fragment, Stage::Fragment);
  const std::string evidence = " (on scene '" + check.scene + "', the colour of " +
                               std::to_string(probed.fragments.colors.size()) + " fragments is " +
                               (per_vertex ? "an affine function of the varyings: it was only interpolated)"
                                           : "no affine function of the varyings: residual " + fixed(nonlinearity * 100, 1) +
                                                 "% of its variation)");
  const std::string gouraud = "this is Gouraud shading: the colour is computed per vertex" +
                              std::string(vertex_line ? " (line " + std::to_string(vertex_line) + ")" : "") +
                              " and interpolated";
  const std::string phong = "this is Phong shading: the normal is interpolated and the colour computed per fragment" +
                            std::string(fragment_line ? " (line " + std::to_string(fragment_line) + ")" : "");
  outcome.output = (per_vertex ? gouraud : phong) + evidence;
  if (per_vertex == wanted_per_vertex) {
    outcome.score = check.points;
    outcome.status = "passed";
  } else {
    outcome.output += "; " + task.name + " asks for " + (wanted_per_vertex ? "Gouraud" : "Phong") + " shading";
  }
}

void SubmissionGrader::vectors_check(const Task& task, const Check& check, TaskState& state, CheckOutcome& outcome) {
  const ReflectionAnalysis& found = analysis(task, check, state);
  if (!found.function.found) {
    outcome.output = found.function.failure;
    return;
  }
  if (!found.function.called) {
    outcome.output = "main never calls " + found.function.definition.name + ", so its inputs cannot be compared";
    return;
  }
  CaptureRequest request;
  request.stage = found.function.stage;
  ReflectionFunction watched = found.function;
  if (watched.whole_shader) {
    // No function to watch: main's own N, L, V (and colour) when it has run, in the fragment
    // shader, or in the vertex shader when the colour is computed there.
    watched.definition.parameters.clear();
    watched.roles.clear();
    for (const Program* program : {&state.programs.fragment, &state.programs.vertex}) {
      for (const LocalVariable& local : program->locals) {
        const char role = role_by_name(local.variable.name);
        // A colour in main is often the result, not the input: only N, L and V are compared.
        if (local.call != 0 || local.is_parameter || role == 0 || role == 'H' || role == 'C' ||
            local.variable.type.glsl_name() != "vec3" ||
            std::find(watched.roles.begin(), watched.roles.end(), role) != watched.roles.end())
          continue;
        watched.roles.push_back(role);
        watched.definition.parameters.push_back({"in", "vec3", local.variable.name});
        request.main_locals.push_back(local.variable.name);
      }
      request.stage = program->stage;
      watched.stage = program->stage;
      if (!watched.roles.empty()) break;
      watched.definition.parameters.clear();
      watched.roles.clear();
      request.main_locals.clear();
    }
    watched.definition.name = "main";
    if (request.main_locals.empty()) {
      outcome.output = "main computes the colour without a reflection function or variables named for N, L or V, so "
                       "only the images judge them";
      return;
    }
  } else {
    request.function = watched.definition.name;
    for (const FunctionParameter& parameter : watched.definition.parameters) request.parameters.push_back(parameter.name);
  }
  const ProbedDraw student = probed_draw(state.programs, state.choice.pair, assignment_.scenes.at(check.scene),
                                         assignment_.limits, {}, &request, false);
  if (!student.drawn.ok) {
    outcome.output = "drawing scene '" + check.scene + "' failed: " + student.drawn.failure;
    return;
  }
  AcceptedAnswer answer;
  answer.per_vertex = request.stage == Stage::Vertex;
  answer.coefficients = Coefficients{0.3, 0.5, 0.8, 50, 0};
  const std::shared_ptr<const ProbedDraw> reference = accepted_.vectors(answer, check.scene);
  const Verdict verdict = judge_vectors(watched, student.capture, reference->capture, check.scene, outcome.pixels);
  outcome.output = verdict.text;
  outcome.score = check.points * verdict.fraction;
  if (verdict.passed) outcome.status = "passed";
}

void SubmissionGrader::toon_check(const Task& task, const Check& check, TaskState& state, CheckOutcome& outcome) {
  const DrawnFrame& drawn = student_frame(state, check.scene);
  if (!drawn.ok) {
    outcome.output = "drawing scene '" + check.scene + "' failed: " + drawn.failure;
    return;
  }
  AcceptedAnswer diffuse;
  diffuse.model = "lambert";
  const AcceptedDrawer::SharedFrame terms_frame = accepted_.terms(diffuse, check.scene);
  const Framebuffer& terms = *terms_frame;
  Verdict verdict;
  if (check.kind == CheckKind::FollowsDiffuse) {
    verdict = judge_follows_diffuse(drawn.frame, terms);
  } else {
    const ReflectionAnalysis& found = analysis(task, check, state);
    verdict = found.function.found && found.function.called
                  ? judge_toon_function(state.choice.pair, found.function, assignment_.limits.step_budget)
                  : judge_toon_image(drawn.frame, terms);
  }
  outcome.output = verdict.text;
  outcome.score = check.points * verdict.fraction;
  if (verdict.passed) outcome.status = "passed";
}

CheckOutcome SubmissionGrader::run_check(const Task& task, const Check& check, size_t index) {
  CheckOutcome outcome = named_outcome(task, check, index, "failed");
  TaskState& state = state_of(task);
  // No pair, or none a browser compiles: said once, in the compile check; the others say why they did not run.
  if (!state.choice.found) {
    outcome.output = check.kind == CheckKind::Compiles ? state.choice.explanation
                                                       : "not graded: no shader pair was found for this task";
    return outcome;
  }
  if (!state.compiled) {
    if (check.kind == CheckKind::Compiles) {
      outcome.output = state.choice.explanation + "; a browser refuses them:\n" + state.compile_failure;
      if (!check.feedback.empty()) outcome.output += check.feedback;
    } else {
      outcome.output = "not graded: the shaders do not compile in a browser (the errors are under '" +
                       task.checks.front().name + "')";
    }
    return outcome;
  }
  switch (check.kind) {
    case CheckKind::Compiles:
      outcome.score = check.points;
      outcome.status = "passed";
      outcome.output = state.choice.explanation + "; both compile, WebGL 1's rules included";
      return outcome;
    case CheckKind::Function: function_check(check, state, outcome); break;
    case CheckKind::Image: image_check(task, check, state, outcome); break;
    case CheckKind::PerFragment:
    case CheckKind::PerVertex: shading_check(task, check, state, outcome); break;
    case CheckKind::Reflection:
    case CheckKind::Coefficients: {
      const ReflectionAnalysis& found = analysis(task, check, state);
      Verdict verdict;
      if (check.kind == CheckKind::Reflection) {
        verdict = judge_reflection(found, task);
      } else {
        std::vector<std::pair<std::string, Coefficients>> image_fits;
        if (!found.ran || !found.function.called)
          for (const auto& [model, hint] : task.hint) {
            const AcceptedAnswer answer = answer_for(task, state, model, task.shading == "per_vertex", false, "lecture");
            image_fits.emplace_back(model, answer.coefficients);
          }
        verdict = judge_coefficients(found, task, image_fits);
      }
      outcome.output = verdict.text;
      outcome.score = check.points * verdict.fraction;
      if (verdict.passed) outcome.status = "passed";
      break;
    }
    case CheckKind::Vectors: vectors_check(task, check, state, outcome); break;
    case CheckKind::DistinctColors: {
      const DrawnFrame& drawn = student_frame(state, check.scene);
      if (!drawn.ok) {
        outcome.output = "drawing scene '" + check.scene + "' failed: " + drawn.failure;
        break;
      }
      double fraction = 0;
      const int colors = major_colors(drawn.frame, fraction);
      outcome.output = std::to_string(colors) + " major colours covering " + percent(fraction) +
                       " of the object (at most " + std::to_string(check.max_colors) + " covering 90%)";
      if (colors >= 2 && colors <= check.max_colors && fraction >= 0.9) {
        outcome.score = check.points;
        outcome.status = "passed";
      }
      break;
    }
    case CheckKind::Quantization:
    case CheckKind::FollowsDiffuse: toon_check(task, check, state, outcome); break;
  }
  if (state.choice.openable) {
    for (PixelNote& note : outcome.pixels) {
      const SceneOptions scene = command_scene(state.choice, assignment_.scenes.at(note.scene), assignment_.limits);
      note.command = note.stage == Stage::Vertex ? debug_vertex_command(scene, static_cast<uint32_t>(note.vertex), 0)
                                                 : debug_pixel_command(scene, ImagePixel{note.x, note.y});
    }
    if (!outcome.pixels.empty()) outcome.output += "\nopen it in the submission's folder: " + outcome.pixels.front().command;
  }
  if (outcome.status != "passed" && !check.feedback.empty()) outcome.output += "\n" + check.feedback;
  return outcome;
}

void SubmissionGrader::run(size_t first_index, const std::function<void(size_t)>& before,
                           const std::function<void(const CheckOutcome&)>& after) {
  size_t index = 0;
  for (const Task& task : assignment_.tasks)
    for (const Check& check : task.checks) {
      if (index >= first_index) {
        before(index);
        CheckOutcome outcome;
        try {
          outcome = run_check(task, check, index);
        } catch (const AssignmentError&) {
          throw;
        } catch (const std::bad_alloc&) {
          outcome = unrun_outcome(assignment_, index, "out of memory",
                                  "the check ran out of memory: grading a submission may use at most " +
                                      std::to_string(assignment_.limits.memory_megabytes) + " MiB (limits.memory_mb)");
        } catch (const std::exception& error) {
          outcome = unrun_outcome(assignment_, index, "failed", std::string("the check could not run: ") + error.what());
        }
        after(outcome);
      }
      ++index;
    }
}

CheckOutcome unrun_outcome(const Assignment& assignment, size_t index, const std::string& status,
                           const std::string& reason) {
  size_t at = 0;
  for (const Task& task : assignment.tasks)
    for (const Check& check : task.checks) {
      if (at++ != index) continue;
      CheckOutcome outcome = named_outcome(task, check, index, status);
      outcome.output = reason;
      return outcome;
    }
  return CheckOutcome{};
}

}  // namespace glint::grade
