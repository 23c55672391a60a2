#include "tools/grade/accepted_set.h"

#include <mutex>

#include <cmath>
#include <cstdio>
#include <limits>

namespace glint::grade {

namespace {

float model_number(const std::string& model) {
  if (model == "lambert") return 0;
  if (model == "phong") return 1;
  if (model == "blinn_phong") return 2;
  if (model == "cook_torrance") return 3;
  return 4;
}

const char* model_name(const std::string& model) {
  if (model == "lambert") return "Lambert";
  if (model == "phong") return "Phong";
  if (model == "blinn_phong") return "Blinn-Phong";
  if (model == "cook_torrance") return "Cook-Torrance";
  return "toon";
}

// The variant of the reflection models an answer draws.
ReflectionVariant variant_of(const AcceptedAnswer& answer) {
  for (const ReflectionVariant& variant : accepted_variants(answer.model))
    if ((variant.specular == SpecularTerm::CookTorranceFresnel) == answer.full_fresnel) return variant;
  return ReflectionVariant{answer.model, true};
}

// Sums, over the pixels both images cover, the rows of the student's colour
// as a linear function of the answer's terms; saturated pixels say nothing.
template <class Row>
void accumulate(LeastSquares& system, const Framebuffer& student, const Framebuffer& base, const Framebuffer& terms,
                Row row_of) {
  for (size_t pixel = 0; pixel < student.covered.size(); ++pixel) {
    if (!student.covered[pixel] || !base.covered[pixel] || !terms.covered[pixel]) continue;
    for (int channel = 0; channel < 3; ++channel) {
      const double value = student.color[pixel * 4 + channel];
      if (value >= 0.999) continue;
      double row[4] = {0, 0, 0, 0};
      row_of(base.color[pixel * 4 + channel], &terms.color[pixel * 4], row);
      system.add(row, value);
    }
  }
}

}  // namespace

std::string AcceptedAnswer::describe() const {
  std::string text = std::string(model_name(model)) + " reflection " + (per_vertex ? "per vertex" : "per fragment");
  if (model != "lambert" && model != "toon")
    text += camera_view ? ", V = normalize(cameraPosition - p)" : ", V = normalize(-p)";
  if (model != "toon") text += ", " + describe_coefficients(variant_of(*this), coefficients);
  return text;
}

AcceptedDrawer::AcceptedDrawer(const Assignment& assignment) : assignment_(assignment) {}

namespace {

// The accepted pair compiled, kept by its whole sources as read now: every
// task of every submission draws with it, and it is the longest shader a
// child compiles. Read afresh each time, so a changed file is compiled anew.
std::shared_ptr<const CompiledPair> compiled_accepted(const ShaderPair& sources) {
  static std::mutex mutex;
  static ShaderPair kept_sources;
  static std::shared_ptr<const CompiledPair> kept;
  std::lock_guard<std::mutex> lock(mutex);
  if (!kept || kept_sources != sources) {
    kept = std::make_shared<const CompiledPair>(compile_pair(sources, grading_material()));
    kept_sources = sources;
  }
  if (!kept->ok()) {
    std::string errors;
    for (const Diagnostic& diagnostic : kept->diagnostics)
      if (diagnostic.severity == Diagnostic::Severity::Error) errors += format_diagnostic(diagnostic) + "\n";
    throw AssignmentError("the accepted pair does not compile:\n" + errors);
  }
  return kept;
}

}  // namespace

void compile_accepted(const Assignment& assignment) { compiled_accepted(load_reference(assignment.accepted)); }

void AcceptedDrawer::compile() {
  if (programs_) return;
  sources_ = load_reference(assignment_.accepted);
  programs_ = compiled_accepted(sources_);
}

FloatUniforms AcceptedDrawer::uniforms(const AcceptedAnswer& answer, bool terms) const {
  return {{"grade_per_vertex", answer.per_vertex ? 1.0f : 0.0f},
          {"grade_model", model_number(answer.model)},
          {"grade_view", answer.camera_view ? 1.0f : 0.0f},
          {"grade_terms", terms ? 1.0f : 0.0f},
          {"grade_ka", static_cast<float>(answer.coefficients.ka)},
          {"grade_kd", static_cast<float>(answer.coefficients.kd)},
          {"grade_ks", static_cast<float>(answer.coefficients.ks)},
          {"grade_n", static_cast<float>(answer.coefficients.n)},
          {"grade_f0", static_cast<float>(answer.coefficients.f0)},
          {"grade_fresnel", answer.full_fresnel ? 1.0f : 0.0f}};
}

AcceptedDrawer::SharedFrame AcceptedDrawer::kept_or_drawn(const std::string& key, const AcceptedAnswer& answer,
                                                          const std::string& scene, bool terms) {
  if (const SharedFrame* kept = kept_.find(key)) {
    ++kept_frames_found_;
    return *kept;
  }
  compile();
  DrawnFrame drawn = draw_programs(*programs_, sources_, assignment_.scenes.at(scene), assignment_.limits,
                                   uniforms(answer, terms));
  if (!drawn.ok) throw AssignmentError("the accepted pair cannot be drawn: " + drawn.failure);
  ++drawn_frames_;
  return kept_.keep(key, std::make_shared<const Framebuffer>(std::move(drawn.frame)));
}

namespace {

// Everything that draws an answer's colour on a scene.
std::string answer_key(const AcceptedAnswer& answer, const std::string& scene) {
  char key[400];
  std::snprintf(key, sizeof key, "%s|%d|%d|%d|%.9g|%.9g|%.9g|%.9g|%.9g|colour|%s", answer.model.c_str(),
                answer.per_vertex, answer.camera_view, answer.full_fresnel, answer.coefficients.ka,
                answer.coefficients.kd, answer.coefficients.ks, answer.coefficients.n, answer.coefficients.f0,
                scene.c_str());
  return key;
}

}  // namespace

AcceptedDrawer::SharedFrame AcceptedDrawer::frame(const AcceptedAnswer& answer, const std::string& scene) {
  return kept_or_drawn(answer_key(answer, scene), answer, scene, false);
}

AcceptedDrawer::SharedFrame AcceptedDrawer::terms(const AcceptedAnswer& answer, const std::string& scene) {
  char key[300];
  std::snprintf(key, sizeof key, "%s|%d|%d|%.9g|terms|%s", answer.model.c_str(), answer.per_vertex,
                answer.camera_view, answer.coefficients.n, scene.c_str());
  return kept_or_drawn(key, answer, scene, true);
}

std::shared_ptr<const ProbedDraw> AcceptedDrawer::vectors(const AcceptedAnswer& answer, const std::string& scene) {
  const std::string key = answer_key(answer, scene);
  if (const auto* kept = kept_vectors_.find(key)) return *kept;
  compile();
  CaptureRequest request;
  request.stage = answer.per_vertex ? Stage::Vertex : Stage::Fragment;
  request.function = "AcceptedReflection";
  request.parameters = {"C", "L", "N", "V_eye", "V_camera"};
  return kept_vectors_.keep(key, std::make_shared<const ProbedDraw>(probed_draw(
                                      *programs_, sources_, assignment_.scenes.at(scene), assignment_.limits,
                                      uniforms(answer, false), &request, false)));
}

bool fit_to_image(AcceptedDrawer& drawer, const Framebuffer& student, const std::string& scene,
                  AcceptedAnswer& answer) {
  if (answer.model == "toon") return false;
  AcceptedAnswer base_answer = answer;
  base_answer.coefficients = Coefficients{1, 0, 0, 1, 0};
  const AcceptedDrawer::SharedFrame base_frame = drawer.frame(base_answer, scene);
  const Framebuffer& base = *base_frame;
  const bool cook_torrance = answer.model == "cook_torrance";
  const bool lambert = answer.model == "lambert";
  answer.full_fresnel = false;
  // The residual, and the coefficients, for one shininess (or roughness).
  auto solve = [&](double n, Coefficients& coefficients) {
    AcceptedAnswer at = answer;
    at.coefficients.n = cook_torrance || answer.per_vertex ? n : 1.0;
    const AcceptedDrawer::SharedFrame terms_frame = drawer.terms(at, scene);
    const Framebuffer& terms = *terms_frame;
    const size_t unknowns = lambert ? 2 : cook_torrance ? 4 : 3;
    LeastSquares system(unknowns);
    accumulate(system, student, base, terms, [&](double color, const float* term, double* row) {
      row[0] = color;
      row[1] = color * term[0];
      if (cook_torrance) {
        row[2] = color * term[1];
        row[3] = color * term[2];
      } else if (!lambert) {
        row[2] = color * (answer.per_vertex ? term[1] : std::pow(std::max(double(term[1]), 0.0), n));
      }
    });
    double residual = std::numeric_limits<double>::infinity();
    const std::vector<double> solution = system.solve_nonnegative(residual);
    coefficients = Coefficients{solution[0], solution[1], 0, lambert ? 0 : n, 0};
    if (cook_torrance) {
      // ks (F0 (X - Y) + Y) / 16 per unit of each term.
      coefficients.ks = solution[3] / 16.0;
      coefficients.f0 = solution[3] > 1e-12 ? std::min(solution[2] / solution[3], 1.0) : 0.0;
    } else if (!lambert) {
      coefficients.ks = solution[2];
    }
    return residual;
  };
  Coefficients best;
  if (lambert) {
    solve(1, best);
  } else {
    std::vector<double> grid;
    if (cook_torrance) {
      for (double m = 0.05; m <= 0.8001; m += 0.05) grid.push_back(m);
    } else if (answer.per_vertex) {
      grid = {1, 2, 4, 8, 12, 16, 20, 25, 30, 40, 50, 60, 80, 100, 130, 160, 200};
    } else {
      for (int n = 1; n <= 200; ++n) grid.push_back(n);
      for (int n = 220; n <= 600; n += 20) grid.push_back(n);
    }
    double best_residual = std::numeric_limits<double>::infinity();
    size_t best_index = 0;
    for (size_t i = 0; i < grid.size(); ++i) {
      Coefficients coefficients;
      const double residual = solve(grid[i], coefficients);
      if (residual < best_residual) {
        best_residual = residual;
        best_index = i;
        best = coefficients;
      }
    }
    const double low = best_index > 0 ? grid[best_index - 1] : grid.front() * 0.5;
    const double high = best_index + 1 < grid.size() ? grid[best_index + 1] : grid.back() * 1.5;
    Coefficients refined;
    const int steps = cook_torrance || answer.per_vertex ? 8 : 30;
    const double n = golden_section_minimum([&](double value) { Coefficients c; return solve(value, c); }, low, high, steps);
    if (solve(n, refined) < best_residual) best = refined;
  }
  answer.coefficients = best;
  return true;
}

}  // namespace glint::grade
