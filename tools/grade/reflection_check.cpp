#include "tools/grade/reflection_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "tools/scene/lowercase.h"

namespace glint::grade {

namespace {

std::string number(double value, const char* format = "%.3g") {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

const char* model_title(const std::string& model) {
  if (model == "lambert") return "Lambert";
  if (model == "phong") return "Phong";
  if (model == "blinn_phong") return "Blinn-Phong";
  if (model == "cook_torrance") return "Cook-Torrance";
  return "toon";
}

// The model a function's name promises, when the task accepts it.
std::string named_model(const std::string& name, const Task& task) {
  const std::string folded = ascii_lowercase(name);
  std::string model;
  if (folded.find("blinn") != std::string::npos) model = "blinn_phong";
  else if (folded.find("cook") != std::string::npos || folded.find("torrance") != std::string::npos) model = "cook_torrance";
  else if (folded.find("phong") != std::string::npos) model = "phong";
  else if (folded.find("lambert") != std::string::npos) model = "lambert";
  else if (folded.find("toon") != std::string::npos || folded.find("cel") != std::string::npos) model = "toon";
  return std::find(task.models.begin(), task.models.end(), model) != task.models.end() ? model : "";
}

const char* specular_text(SpecularTerm term) {
  switch (term) {
    case SpecularTerm::None: return "no specular term";
    case SpecularTerm::RdotV: return "R·V";
    case SpecularTerm::NdotH: return "N·H";
    case SpecularTerm::RdotL: return "R·L";
    case SpecularTerm::NdotR: return "N·R (= N·L)";
    case SpecularTerm::HdotV: return "H·V (= H·L)";
    case SpecularTerm::NdotUnnormalizedH: return "N·(L + V) with H = L + V not normalized";
    case SpecularTerm::CookTorranceSchlick: return "Cook-Torrance's D F G / (4 (N·L)(N·V)) with Schlick's F";
    case SpecularTerm::CookTorranceFresnel: return "Cook-Torrance's D F G / (4 (N·L)(N·V)) with the full Fresnel F";
    case SpecularTerm::CookTorranceFresnelMinusOne: return "a Fresnel term with c(g − c) − 1 in the denominator and no ½";
    case SpecularTerm::CookTorranceFresnelLinear: return "a Fresnel term with 2(g + c) + (g + c) for 2(g + c)²";
  }
  return "";
}

bool is_cook_torrance(SpecularTerm term) {
  return term == SpecularTerm::CookTorranceSchlick || term == SpecularTerm::CookTorranceFresnel ||
         term == SpecularTerm::CookTorranceFresnelMinusOne || term == SpecularTerm::CookTorranceFresnelLinear;
}

// The student's line of the first call to one of `names` in the function.
uint32_t line_of_call(const FunctionDefinition& function, std::initializer_list<const char*> names) {
  for (const FunctionCall& call : function.calls)
    for (const char* name : names)
      if (call.name == name) return call.line;
  return function.line;
}

std::string at_line(uint32_t line) { return line ? " (line " + std::to_string(line) + ")" : ""; }

std::string values_text(const glm::dvec3& value) { return vector_text(&value.x, 3); }

// What differs between the variant the function behaves as and the one it
// should be, term by term, with the line of the student's code it is in.
std::vector<std::string> term_differences(const ReflectionVariant& found, const ReflectionVariant& expected,
                                          const FunctionDefinition& function) {
  std::vector<std::string> lines;
  const uint32_t specular_line = line_of_call(function, {"pow", "exp", "sqrt"});
  if (found.diffuse != expected.diffuse) {
    const char* used = found.diffuse == DiffuseTerm::RdotL ? "max(R·L, 0)" : "nothing";
    lines.push_back(std::string("your diffuse term uses ") + used + " where the lecture uses max(N·L, 0)" +
                    at_line(line_of_call(function, {"max", "dot"})));
  }
  if (found.specular != expected.specular) {
    if (expected.specular == SpecularTerm::None) {
      lines.push_back(std::string("your function adds a specular term (") + specular_text(found.specular) +
                      ") that Lambert's model does not have" + at_line(specular_line));
    } else if (found.specular == SpecularTerm::None) {
      lines.push_back(std::string("your function has no specular term; the lecture's uses ") +
                      specular_text(expected.specular));
    } else if (is_cook_torrance(found.specular) || is_cook_torrance(expected.specular)) {
      const std::string yours = is_cook_torrance(found.specular)
                                    ? specular_text(found.specular)
                                    : std::string("max(") + specular_text(found.specular) + ", 0)^n";
      lines.push_back("your specular term is " + yours + " where the model uses " + specular_text(expected.specular) +
                      at_line(specular_line));
    } else {
      lines.push_back(std::string("your specular uses ") + specular_text(found.specular) + " where " +
                      (expected.model == "blinn_phong" ? "Blinn-Phong" : "the lecture") + " uses " +
                      specular_text(expected.specular) + at_line(specular_line));
    }
  }
  if (found.zeroed != expected.zeroed && found.specular != SpecularTerm::None)
    lines.push_back("your highlight is not removed where N·L <= 0 (light behind the surface): the lecture sets "
                    "ds = 0 there" + at_line(specular_line));
  return lines;
}

// The output at the labelled points that show one term each: ambient only,
// ambient and diffuse, and the highlight at its strongest.
std::vector<std::string> term_by_term(const ReflectionAnalysis& analysis, const VariantFit& expected) {
  struct Probe {
    const char* label;
    const char* term;
  };
  const Probe probes[] = {{"light behind the surface", "ambient"},
                          {"light at 30°, viewer at 60° across", "ambient + diffuse"},
                          {"viewer in the mirror direction (R·V = 1)", "with the highlight"},
                          {"light just below the horizon (N·L < 0)", "no highlight below the horizon"}};
  std::vector<std::string> lines;
  for (const Probe& probe : probes)
    for (size_t p = 0; p < analysis.points.size(); ++p) {
      if (analysis.points[p].label != probe.label || analysis.points[p].C != glm::dvec3(1.0)) continue;
      const glm::dvec3 want = evaluate(expected.variant, expected.coefficients, analysis.points[p]);
      const glm::dvec3 got = analysis.run.results[p];
      if (!std::isfinite(want.x + want.y + want.z)) break;
      double error = 0;
      for (int c = 0; c < 3; ++c) error = std::max(error, std::isfinite(got[c]) ? std::abs(got[c] - want[c]) : 1e9);
      lines.push_back(std::string(probe.term) + " (" + probe.label + ", white C): yours " + values_text(got) +
                      ", expected " + values_text(want) + (error <= analysis.tolerance ? " — agrees" : " — differs"));
      break;
    }
  return lines;
}

}  // namespace

const VariantFit* ReflectionAnalysis::best_of(const std::string& model) const {
  const VariantFit* best = nullptr;
  for (const VariantFit& fit : fits)
    if (fit.variant.accepted && fit.variant.model == model && (best == nullptr || fit.max_error < best->max_error))
      best = &fit;
  return best;
}

const VariantFit* ReflectionAnalysis::closest_of(const std::string& model) const {
  const VariantFit* best = nullptr;
  for (const VariantFit& fit : fits)
    if (fit.variant.model == model && (best == nullptr || fit.max_error < best->max_error)) best = &fit;
  return best;
}

ReflectionAnalysis analyse_reflection(const ShaderPair& pair, const Task& task, double tolerance, uint64_t step_budget) {
  ReflectionAnalysis analysis;
  analysis.tolerance = tolerance;
  analysis.function = find_reflection_function(pair, task.find.functions);
  if (!analysis.function.found) {
    analysis.failure = analysis.function.failure;
    return analysis;
  }
  // Toon shading is judged by its sweeps, not by a fit.
  if (task.models.size() == 1 && task.models.front() == "toon") return analysis;
  analysis.points = shading_points(256, 0x5eed);
  analysis.run = run_reflection_function(pair, analysis.function, analysis.points, step_budget);
  if (!analysis.run.ran) {
    analysis.failure = analysis.run.failure;
    return analysis;
  }
  const bool cook_torrance = std::find(task.models.begin(), task.models.end(), "cook_torrance") != task.models.end();
  // The task's models first, then the others a function could be confused with, then the mistakes.
  std::vector<ReflectionVariant> variants;
  for (int pass = 0; pass < 3; ++pass)
    for (const ReflectionVariant& variant : reflection_variants()) {
      const bool in_task = std::find(task.models.begin(), task.models.end(), variant.model) != task.models.end();
      if (variant.model == "cook_torrance" && !cook_torrance) continue;
      const int wanted = variant.accepted ? (in_task ? 0 : 1) : in_task ? 2 : -1;
      if (wanted == pass) variants.push_back(variant);
    }
  analysis.fits = fit_variants(variants, analysis.points, analysis.run.results, tolerance);
  analysis.ran = true;
  return analysis;
}

Verdict judge_reflection(const ReflectionAnalysis& analysis, const Task& task) {
  Verdict verdict;
  if (!analysis.ran) {
    verdict.text = analysis.failure;
    return verdict;
  }
  const FunctionDefinition& function = analysis.function.definition;
  const std::string name = analysis.function.whole_shader
                               ? "the colour main computes (line " + std::to_string(function.line) +
                                     ", no reflection function)"
                               : function.name + " (line " + std::to_string(function.line) + ")";
  const VariantFit& best = analysis.fits.front();
  const size_t inputs = analysis.points.size();
  // Where L + V = 0 the half vector does not exist: a NaN there is the formula's, not the student's.
  auto undefined_at = [&](size_t p) {
    const glm::dvec3& value = analysis.run.results[p];
    return !std::isfinite(value.x + value.y + value.z) && half_vector_defined(analysis.points[p]);
  };
  size_t undefined = 0;
  for (size_t p = 0; p < inputs; ++p) undefined += undefined_at(p);
  const bool accepted = best.variant.accepted && best.max_error <= analysis.tolerance &&
                        std::find(task.models.begin(), task.models.end(), best.variant.model) != task.models.end();
  if (accepted && undefined == 0) {
    verdict.passed = true;
    verdict.fraction = 1;
    verdict.text = name + " is " + best.variant.description + " with " +
                   describe_coefficients(best.variant, best.coefficients) + ": it agrees on all " +
                   std::to_string(inputs) + " inputs (largest difference " + number(best.max_error, "%.2g") + ")";
    return verdict;
  }
  // The model the student meant: the one the name says, else the task's closest.
  std::string expected_model = named_model(function.name, task);
  const VariantFit* expected = expected_model.empty() ? nullptr : analysis.best_of(expected_model);
  if (expected == nullptr)
    for (const std::string& model : task.models) {
      const VariantFit* fit = analysis.best_of(model);
      if (fit != nullptr && (expected == nullptr || fit->max_error < expected->max_error)) expected = fit;
    }
  std::vector<std::string> lines;
  if (undefined > 0) {
    size_t first = 0;
    while (first < inputs && !undefined_at(first)) ++first;
    std::string where = analysis.run.undefined.empty()
                            ? "glint check finds no operation outside its domain there"
                            : "glint check: " + analysis.run.undefined.front();
    lines.push_back(name + " returns NaN or Inf on " + std::to_string(undefined) + " of " + std::to_string(inputs) +
                    " inputs, e.g. at " + describe_point(analysis.points[first]) +
                    (analysis.points[first].label.empty() ? "" : " (" + analysis.points[first].label + ")") + "; " + where);
  }
  if (best.max_error <= analysis.tolerance && !accepted) {
    lines.push_back(name + " behaves exactly as " + best.variant.description + " (" +
                    describe_coefficients(best.variant, best.coefficients) + ")");
    if (best.variant.accepted && expected != nullptr)
      lines.push_back("it implements " + std::string(model_title(best.variant.model)) + " reflection, not " +
                      model_title(expected->variant.model) + " reflection as " + task.name + " asks");
  } else if (!accepted && expected != nullptr) {
    lines.push_back(name + " matches none of the accepted models; the closest is " + expected->variant.description +
                    " with " + describe_coefficients(expected->variant, expected->coefficients) +
                    " (largest difference " + number(expected->max_error, "%.2g") + ")");
  }
  if (expected != nullptr) {
    const bool exact = best.max_error <= analysis.tolerance;
    const ReflectionVariant& found = exact ? best.variant : expected->variant;
    for (const std::string& line : term_differences(found, expected->variant, function)) lines.push_back(line);
    // The model as the lecture means it with the student's own coefficients, term by term.
    VariantFit meant = *expected;
    if (exact && best.variant.model == expected->variant.model) meant.coefficients = best.coefficients;
    if (!exact || found.model == expected->variant.model)
      for (const std::string& line : term_by_term(analysis, meant)) lines.push_back("  " + line);
    // The input where the student's function is furthest from the model they meant.
    size_t worst = inputs;
    double worst_error = analysis.tolerance;
    for (size_t p = 0; p < inputs; ++p) {
      const glm::dvec3 want = evaluate(meant.variant, meant.coefficients, analysis.points[p]);
      const glm::dvec3& got = analysis.run.results[p];
      if (!std::isfinite(want.x + want.y + want.z) || !std::isfinite(got.x + got.y + got.z)) continue;
      double error = 0;
      for (int c = 0; c < 3; ++c) error = std::max(error, std::abs(got[c] - want[c]) / std::max(1.0, std::abs(want[c])));
      if (error > worst_error) {
        worst_error = error;
        worst = p;
      }
    }
    if (worst < inputs) {
      const ShadingPoint& point = analysis.points[worst];
      lines.push_back("the largest difference is at " + describe_point(point) +
                      (point.label.empty() ? "" : " (" + point.label + ")") + ": expected " +
                      values_text(evaluate(meant.variant, meant.coefficients, point)) + ", yours " +
                      values_text(analysis.run.results[worst]));
    }
  }
  for (size_t i = 0; i < lines.size(); ++i) verdict.text += (i ? "\n" : "") + lines[i];
  return verdict;
}

Verdict judge_coefficients(const ReflectionAnalysis& analysis, const Task& task,
                           const std::vector<std::pair<std::string, Coefficients>>& image_fits) {
  Verdict verdict;
  std::string model;
  Coefficients found;
  ReflectionVariant variant;
  if (analysis.ran) {
    for (const VariantFit& fit : analysis.fits)
      if (task.hint.count(fit.variant.model)) {
        model = fit.variant.model;
        found = fit.coefficients;
        variant = fit.variant;
        break;
      }
  }
  for (const auto& [fitted_model, coefficients] : image_fits)
    if (model.empty() && task.hint.count(fitted_model)) {
      model = fitted_model;
      found = coefficients;
      variant = accepted_variants(fitted_model).front();
    }
  if (model.empty()) {
    verdict.text = analysis.ran ? "the function is none of the models the hint gives coefficients for"
                                : analysis.failure + "; nor could the image be fitted";
    return verdict;
  }
  const HintCoefficients& hint = task.hint.at(model);
  const bool specular = variant.specular != SpecularTerm::None;
  const bool same = std::abs(found.ka - hint.ka) <= 0.01 && std::abs(found.kd - hint.kd) <= 0.01 &&
                    (!specular || (std::abs(found.ks - hint.ks) <= 0.01 && std::abs(found.n - hint.n) <= 0.02 * hint.n));
  const Coefficients expected{hint.ka, hint.kd, hint.ks, hint.n, 0};
  const std::string source = analysis.ran ? "" : " (fitted to the image)";
  if (same) {
    verdict.passed = true;
    verdict.fraction = 1;
    verdict.text = "the hint's coefficients for " + std::string(model_title(model)) + " reflection: " +
                   describe_coefficients(variant, found) + source;
  } else {
    verdict.text = describe_coefficients(variant, found) + source + ", where the lecture's hint for " +
                   model_title(model) + " reflection has " + describe_coefficients(variant, expected) +
                   "; the model may be right, but the task asks for the hint's coefficients";
  }
  return verdict;
}

Quantization quantization_of(const std::vector<double>& response) {
  Quantization result;
  if (response.size() < 3) return result;
  const auto [low, high] = std::minmax_element(response.begin(), response.end());
  const double range = *high - *low;
  result.varies = range > 0.02;
  const double jump = std::max(0.02, 0.08 * range);
  size_t flat = 0, last_jump = 0;
  bool any_jump = false;
  for (size_t i = 1; i < response.size(); ++i) {
    const double step = std::abs(response[i] - response[i - 1]);
    if (step < 1e-5) ++flat;
    if (step > jump) {
      if (!any_jump || i > last_jump + 1) ++result.bands;
      any_jump = true;
      last_jump = i;
    }
  }
  result.flat = double(flat) / double(response.size() - 1);
  return result;
}

namespace {

double luminance(const glm::dvec3& color) { return (color.x + color.y + color.z) / 3.0; }

// Full marks for flat bands; two thirds for bands that keep a gradient.
double toon_fraction(const Quantization& quantization) {
  if (!quantization.varies || quantization.bands < 2) return 0;
  return quantization.flat >= 0.9 ? 1.0 : 2.0 / 3.0;
}

std::string quantization_text(const char* what, const Quantization& quantization) {
  if (!quantization.varies) return std::string(what) + ": the same colour everywhere";
  char text[200];
  std::snprintf(text, sizeof text, "%s: %d band%s, flat over %.0f%% of it", what, quantization.bands,
                quantization.bands == 1 ? "" : "s", quantization.flat * 100.0);
  std::string line = text;
  if (quantization.bands < 2) line += " — a continuous gradient, not toon bands";
  else if (quantization.flat < 0.9) line += " — bands that keep a gradient (a step multiplied by a continuous term)";
  return line;
}

}  // namespace

Verdict judge_toon_function(const ShaderPair& pair, const ReflectionFunction& function, uint64_t step_budget) {
  Verdict verdict;
  const std::vector<ShadingPoint> diffuse = diffuse_sweep(600), specular = specular_sweep(300);
  FunctionRun diffuse_run = run_reflection_function(pair, function, diffuse, step_budget);
  FunctionRun specular_run = run_reflection_function(pair, function, specular, step_budget);
  if (!diffuse_run.ran || !specular_run.ran) {
    verdict.text = diffuse_run.ran ? specular_run.failure : diffuse_run.failure;
    return verdict;
  }
  auto response = [](const FunctionRun& run, bool& finite) {
    std::vector<double> values;
    for (const glm::dvec3& color : run.results) {
      finite = finite && std::isfinite(color.x + color.y + color.z);
      values.push_back(luminance(color));
    }
    return values;
  };
  bool finite = true;
  const Quantization diffuse_bands = quantization_of(response(diffuse_run, finite));
  const Quantization specular_bands = quantization_of(response(specular_run, finite));
  const std::string name = function.definition.name + " (line " + std::to_string(function.definition.line) + ")";
  if (!finite) {
    verdict.text = name + " returns NaN or Inf on the sweeps" +
                   (diffuse_run.undefined.empty() ? "" : "; glint check: " + diffuse_run.undefined.front());
    return verdict;
  }
  verdict.text = name + ", " + quantization_text("the diffuse response (N·L from 1 to 0)", diffuse_bands);
  double fraction = toon_fraction(diffuse_bands);
  if (specular_bands.varies) {
    verdict.text += "\n" + name + ", " + quantization_text("the specular response (the viewer leaving the mirror direction)", specular_bands);
    fraction = (fraction + toon_fraction(specular_bands)) / 2.0;
  }
  verdict.fraction = fraction;
  verdict.passed = fraction >= 1.0;
  return verdict;
}

namespace {

// Covered pixels of both, sorted by N·L: (N·L, the student's luminance, the student's 8-bit colour).
struct PixelPair {
  double diffuse, brightness;
  uint32_t color;
};

std::vector<PixelPair> pixel_pairs(const Framebuffer& student, const Framebuffer& terms) {
  std::vector<PixelPair> pairs;
  const std::vector<uint8_t> bytes = student.rgba8();
  for (size_t pixel = 0; pixel < student.covered.size(); ++pixel) {
    if (!student.covered[pixel] || !terms.covered[pixel]) continue;
    const glm::dvec3 color(student.color[pixel * 4], student.color[pixel * 4 + 1], student.color[pixel * 4 + 2]);
    pairs.push_back({terms.color[pixel * 4], luminance(color),
                     uint32_t(bytes[pixel * 4]) << 16 | uint32_t(bytes[pixel * 4 + 1]) << 8 | bytes[pixel * 4 + 2]});
  }
  std::sort(pairs.begin(), pairs.end(), [](const PixelPair& a, const PixelPair& b) { return a.diffuse < b.diffuse; });
  return pairs;
}

}  // namespace

Verdict judge_toon_image(const Framebuffer& student, const Framebuffer& terms) {
  Verdict verdict;
  const std::vector<PixelPair> pairs = pixel_pairs(student, terms);
  if (pairs.size() < 200) {
    verdict.text = "too little of the object is drawn to judge its bands";
    return verdict;
  }
  // The response: the median brightness of equal-sized groups of pixels along N·L.
  const size_t groups = 80;
  std::vector<double> response;
  for (size_t g = 0; g < groups; ++g) {
    std::vector<double> values;
    for (size_t i = g * pairs.size() / groups; i < (g + 1) * pairs.size() / groups; ++i) values.push_back(pairs[i].brightness);
    std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2), values.end());
    response.push_back(values[values.size() / 2]);
  }
  Quantization bands = quantization_of(response);
  size_t same = 0;
  for (size_t i = 1; i < pairs.size(); ++i) same += pairs[i].color == pairs[i - 1].color;
  bands.flat = double(same) / double(pairs.size() - 1);
  verdict.fraction = toon_fraction(bands);
  verdict.passed = verdict.fraction >= 1.0;
  verdict.text = "no toon function was found, so the image was judged: " +
                 quantization_text("its brightness against N·L", bands);
  return verdict;
}

Verdict judge_follows_diffuse(const Framebuffer& student, const Framebuffer& terms) {
  Verdict verdict;
  std::vector<PixelPair> pairs = pixel_pairs(student, terms);
  if (pairs.size() < 50) {
    verdict.text = "too little of the object is drawn";
    return verdict;
  }
  // Spearman's rank correlation, ties given their mean rank.
  auto ranks = [&](auto key) {
    std::vector<size_t> order(pairs.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return key(pairs[a]) < key(pairs[b]); });
    std::vector<double> rank(pairs.size());
    for (size_t i = 0; i < order.size();) {
      size_t j = i;
      while (j + 1 < order.size() && key(pairs[order[j + 1]]) == key(pairs[order[i]])) ++j;
      for (size_t k = i; k <= j; ++k) rank[order[k]] = (double(i) + double(j)) / 2.0;
      i = j + 1;
    }
    return rank;
  };
  const std::vector<double> a = ranks([](const PixelPair& p) { return p.diffuse; });
  const std::vector<double> b = ranks([](const PixelPair& p) { return p.brightness; });
  const double mean = (double(pairs.size()) - 1.0) / 2.0;
  double covariance = 0, variance_a = 0, variance_b = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    covariance += (a[i] - mean) * (b[i] - mean);
    variance_a += (a[i] - mean) * (a[i] - mean);
    variance_b += (b[i] - mean) * (b[i] - mean);
  }
  const double correlation = variance_a > 0 && variance_b > 0 ? covariance / std::sqrt(variance_a * variance_b) : 0.0;
  verdict.passed = correlation >= 0.7;
  verdict.fraction = verdict.passed ? 1 : 0;
  verdict.text = "the brightness follows N·L with a rank correlation of " + number(correlation, "%.2f") + " (needs 0.70)";
  if (!verdict.passed) verdict.text += ": the brightest band should face the light, the darkest face away from it";
  return verdict;
}

}  // namespace glint::grade
