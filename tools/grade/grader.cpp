#include "tools/grade/grader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "frontend/static_checks.h"
#include "tools/grade/function_check.h"
#include "runtime/compare.h"
#include "runtime/image.h"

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

std::string vector_text(const std::array<float, 4>& value, int components) {
  std::string text = "(";
  char number[32];
  for (int i = 0; i < components; ++i) {
    std::snprintf(number, sizeof number, "%.4g", value[i]);
    text += (i ? ", " : "") + std::string(number);
  }
  return text + ")";
}

int components_of(const std::string& type) {
  return type == "float" ? 1 : type == "vec2" ? 2 : type == "vec3" ? 3 : 4;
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
  MaterialOptions options;
  options.vertex_colors = true;
  std::string text;
  for (const StaticFinding& finding : check_static(pair, options, programs)) {
    if (finding.severity != Diagnostic::Severity::Error) continue;
    text += finding.file + (finding.line ? ":" + std::to_string(finding.line) : "") +
            (finding.line && finding.column ? ":" + std::to_string(finding.column) : "") + ": error: " + finding.message +
            (finding.kind == "compile-error" ? "" : " [" + finding.kind + "]") + "\n";
    if (!finding.hint.empty()) text += "  hint: " + finding.hint + "\n";
  }
  return text;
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
      if (check.kind == CheckKind::Compiles || check.kind == CheckKind::Function) continue;
      for (const std::string& reference : check.references) get(reference, check.scene);
      for (const std::string& baseline : check.baselines) get(baseline, check.scene);
    }
}

struct SubmissionGrader::TaskState {
  PairChoice choice;
  bool compiled = false;
  CompiledPair programs;
  std::string compile_failure;
  std::map<std::string, DrawnFrame> frames;
};

SubmissionGrader::SubmissionGrader(const Assignment& assignment, const Submission& submission,
                                   std::vector<PairChoice> choices, ReferenceFrames& references,
                                   std::string image_folder)
    : assignment_(assignment), submission_(submission), choices_(std::move(choices)), references_(references),
      image_folder_(std::move(image_folder)) {}

SubmissionGrader::~SubmissionGrader() = default;

SubmissionGrader::TaskState& SubmissionGrader::state_of(const Task& task) {
  auto found = states_.find(task.id);
  if (found != states_.end()) return *found->second;
  auto state = std::make_unique<TaskState>();
  for (size_t t = 0; t < assignment_.tasks.size(); ++t)
    if (assignment_.tasks[t].id == task.id && t < choices_.size()) state->choice = choices_[t];
  if (state->choice.found) {
    MaterialOptions options;
    options.vertex_colors = true;
    try {
      state->programs = compile_pair(state->choice.pair, options);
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

CheckOutcome SubmissionGrader::run_check(const Task& task, const Check& check, size_t index) {
  CheckOutcome outcome;
  outcome.index = index;
  outcome.task_id = task.id;
  outcome.task_name = task.name;
  outcome.name = check.name;
  outcome.max_score = check.points;
  outcome.visibility = check.visibility;
  outcome.status = "failed";
  TaskState& state = state_of(task);
  auto fail = [&](const std::string& why) {
    outcome.output = why;
    if (!check.feedback.empty()) outcome.output += "\n" + check.feedback;
    return outcome;
  };
  auto pass = [&](const std::string& why) {
    outcome.status = "passed";
    outcome.score = check.points;
    outcome.output = why;
    return outcome;
  };
  // No pair, or none a browser compiles: said once, in the compile check; the others say why they did not run.
  if (!state.choice.found) {
    outcome.output = check.kind == CheckKind::Compiles ? state.choice.explanation
                                                       : "not graded: no shader pair was found for this task";
    return outcome;
  }
  if (!state.compiled) {
    if (check.kind != CheckKind::Compiles) {
      outcome.output = "not graded: the shaders do not compile in a browser (the errors are under '" +
                       task.checks.front().name + "')";
      return outcome;
    }
    return fail(state.choice.explanation + "; a browser refuses them:\n" + state.compile_failure);
  }
  if (check.kind == CheckKind::Compiles) return pass(state.choice.explanation + "; both compile, WebGL 1's rules included");

  if (check.kind == CheckKind::Function) {
    const std::vector<FunctionSample> samples = function_samples(check);
    FunctionRun student = run_function(state.choice.pair, check, samples, assignment_.limits.step_budget);
    if (!student.ran) return fail(student.failure);
    FunctionRun reference =
        run_function(references_.sources(check.references.front()), check, samples, assignment_.limits.step_budget);
    if (!reference.ran) throw AssignmentError("reference function check '" + check.name + "': " + reference.failure);
    const int components = components_of(check.return_type);
    const std::string function = check.function.substr(0, check.function.find('|'));
    size_t wrong = 0, worst = 0, first_extreme = samples.size();
    double worst_error = -1;
    for (size_t s = 0; s < samples.size(); ++s) {
      double error = 0;
      for (int c = 0; c < components; ++c) {
        const double expected = reference.results[s][c], got = student.results[s][c];
        const double scale = std::max(1.0, std::abs(expected));
        error = std::isfinite(got) ? std::max(error, std::abs(got - expected) / scale) : 1e30;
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
    if (wrong == 0)
      return pass(function + " agrees with the reference on all " + count + " (within " +
                  fixed(check.function_tolerance, 4) + ")");
    // Name an extreme case when one fails: it says more than a random input.
    const size_t shown = first_extreme < samples.size() ? first_extreme : worst;
    std::string where = samples[shown].label.empty() ? "" : " (" + samples[shown].label + ")";
    return fail(function + " differs from the reference on " + std::to_string(wrong) + " of " + count +
                ", e.g. at " + describe_sample(check, samples[shown]) + where + ": expected " +
                vector_text(reference.results[shown], components) + ", got " +
                vector_text(student.results[shown], components));
  }

  const DrawnFrame& drawn = student_frame(state, check.scene);
  if (!drawn.ok) return fail("drawing scene '" + check.scene + "' failed: " + drawn.failure);
  const Framebuffer& student = drawn.frame;

  if (check.kind == CheckKind::DistinctColors) {
    double fraction = 0;
    const int colors = major_colors(student, fraction);
    const std::string measured = std::to_string(colors) + " major colours covering " + percent(fraction) +
                                 " of the object (at most " + std::to_string(check.max_colors) + " covering 90%)";
    if (colors >= 2 && colors <= check.max_colors && fraction >= 0.9) return pass(measured);
    return fail(measured);
  }

  if (check.kind == CheckKind::PerFragment || check.kind == CheckKind::PerVertex) {
    size_t best = 0;
    double best_distance = 1e30;
    for (size_t i = 0; i < check.references.size(); ++i) {
      const double distance = mean_difference(student, references_.get(check.references[i], check.scene));
      if (distance < best_distance) {
        best_distance = distance;
        best = i;
      }
    }
    const Framebuffer& reference = references_.get(check.references[best], check.scene);
    const Framebuffer& baseline = references_.get(check.baselines[best], check.scene);
    const double student_from_baseline = mean_difference(student, baseline);
    const double reference_from_baseline = mean_difference(reference, baseline);
    const bool passed = student_from_baseline >= check.min_ratio * reference_from_baseline &&
                        best_distance < student_from_baseline;
    const char* expected = check.kind == CheckKind::PerFragment ? "per fragment (Phong shading)"
                                                                : "per vertex (Gouraud shading)";
    const char* other = check.kind == CheckKind::PerFragment ? "per-vertex" : "per-fragment";
    const std::string measured = "mean difference from the " + std::string(other) + " image: yours " +
                                 fixed(student_from_baseline) + " levels, the reference's " +
                                 fixed(reference_from_baseline) + "; from the reference: " + fixed(best_distance);
    if (passed) return pass("lighting is evaluated " + std::string(expected) + ": " + measured);
    write_images(outcome, student, reference);
    return fail("the image looks like " + std::string(other) + " lighting, not " + expected + ": " + measured);
  }

  // Image checks: the best of the accepted references counts.
  size_t best = 0;
  double best_within = -1;
  std::vector<FrameComparison> comparisons;
  for (size_t i = 0; i < check.references.size(); ++i) {
    comparisons.push_back(compare_frames(student, references_.get(check.references[i], check.scene), check.tolerance));
    const FrameComparison& comparison = comparisons.back();
    // Pixels only one side covers are not within tolerance.
    const double within = comparison.coverage.covered_either
                              ? double(comparison.shading.both.within_tolerance) / double(comparison.coverage.covered_either)
                              : 1.0;
    if (within > best_within) {
      best_within = within;
      best = i;
    }
  }
  const Framebuffer& reference = references_.get(check.references[best], check.scene);
  const FrameComparison& comparison = comparisons[best];
  std::string measured = percent(best_within) + " of pixels within " + std::to_string(check.tolerance) + " levels";
  bool passed = true;
  if (check.min_within > 0) {
    measured += " (needs " + percent(check.min_within) + ")";
    passed = passed && best_within >= check.min_within;
  }
  if (check.min_psnr > 0) {
    const double value = psnr(student, reference);
    measured += ", PSNR " + fixed(value, 1) + " dB (needs " + fixed(check.min_psnr, 1) + ")";
    passed = passed && value >= check.min_psnr;
  }
  if (check.min_ssim > 0) {
    const double value = ssim(student, reference);
    measured += ", SSIM " + fixed(value, 3) + " (needs " + fixed(check.min_ssim, 3) + ")";
    passed = passed && value >= check.min_ssim;
  }
  const double mismatch = comparison.coverage.mismatch_fraction;
  if (check.max_coverage_mismatch < 1) {
    measured += ", coverage mismatch " + percent(mismatch) + " (at most " + percent(check.max_coverage_mismatch) + ")";
    passed = passed && mismatch <= check.max_coverage_mismatch;
  }
  if (check.references.size() > 1) measured += "; closest reference: " + check.references[best];
  if (passed) return pass(measured);
  write_images(outcome, student, reference);
  const double brightness = mean_brightness(student) - mean_brightness(reference);
  if (comparison.coverage.covered_glint == 0) {
    measured += "; nothing was drawn";
  } else if (std::abs(brightness) >= 3) {
    measured += "; the object is on average " + fixed(std::abs(brightness), 1) + " levels " +
                (brightness < 0 ? "darker" : "brighter") + " than the reference";
  }
  return fail(measured);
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
          outcome = unrun_outcome(assignment_, index, "failed",
                                  "the check ran out of memory (the cap is " +
                                      std::to_string(assignment_.limits.memory_megabytes) + " MiB)");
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
      CheckOutcome outcome;
      outcome.index = index;
      outcome.task_id = task.id;
      outcome.task_name = task.name;
      outcome.name = check.name;
      outcome.max_score = check.points;
      outcome.visibility = check.visibility;
      outcome.status = status;
      outcome.output = reason;
      return outcome;
    }
  return CheckOutcome{};
}

}  // namespace glint::grade
