#include "tools/grade/reflection_models.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>

namespace glint::grade {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_cook_torrance(SpecularTerm term) {
  return term == SpecularTerm::CookTorranceSchlick || term == SpecularTerm::CookTorranceFresnel ||
         term == SpecularTerm::CookTorranceFresnelMinusOne || term == SpecularTerm::CookTorranceFresnelLinear;
}

// What a point's specular term is made of that no coefficient changes: the
// cosine a Phong-like term raises to n, or Cook-Torrance's cosines. The fits
// evaluate each point hundreds of times, for every shininess or roughness.
struct SpecularInputs {
  double NL = 0;
  double cosine = 0;                 // what a Phong-like term raises to n
  bool half_vector_undefined = false;  // L + V is 0: H, and any term of it, is undefined
  bool cook_torrance_zero = false;     // a cosine of Cook-Torrance's is not positive
  double NV = 0, NH = 0, VH = 0;
};

SpecularInputs specular_inputs(const ReflectionVariant& variant, const ShadingPoint& point) {
  SpecularInputs inputs;
  const double NL = glm::dot(point.N, point.L);
  inputs.NL = NL;
  const glm::dvec3 R = 2.0 * NL * point.N - point.L;
  const glm::dvec3 sum = point.L + point.V;
  const double sum_length = glm::length(sum);
  switch (variant.specular) {
    case SpecularTerm::None: break;
    case SpecularTerm::RdotV: inputs.cosine = glm::dot(R, point.V); break;
    case SpecularTerm::RdotL: inputs.cosine = glm::dot(R, point.L); break;
    case SpecularTerm::NdotR: inputs.cosine = glm::dot(point.N, R); break;
    case SpecularTerm::NdotUnnormalizedH: inputs.cosine = glm::dot(point.N, sum); break;
    case SpecularTerm::NdotH:
    case SpecularTerm::HdotV:
      inputs.half_vector_undefined = sum_length < 1e-9;
      if (!inputs.half_vector_undefined)
        inputs.cosine = variant.specular == SpecularTerm::NdotH ? glm::dot(point.N, sum) / sum_length
                                                                 : glm::dot(point.V, sum) / sum_length;
      break;
    default: {
      // Cook-Torrance: undefined where H is, 0 where the reference's guard cuts it.
      inputs.half_vector_undefined = sum_length < 1e-9;
      if (inputs.half_vector_undefined) break;
      const glm::dvec3 H = sum / sum_length;
      inputs.NV = glm::dot(point.N, point.V);
      inputs.NH = glm::dot(point.N, H);
      inputs.VH = glm::dot(point.V, H);
      inputs.cook_torrance_zero = NL <= 0 || inputs.NV <= 0 || inputs.NH <= 0 || inputs.VH <= 0;
      break;
    }
  }
  return inputs;
}

// Cook-Torrance's specular term without the Fresnel factor: Beckmann D
// (roughness m) times the masking term G over 4 (N·L)(N·V); 0 where any of
// the cosines is not positive, as the reference guards it.
double cook_torrance_base(const SpecularInputs& inputs, double m) {
  if (inputs.half_vector_undefined) return kNaN;
  if (inputs.cook_torrance_zero) return 0.0;
  const double NL = inputs.NL, NV = inputs.NV, NH = inputs.NH, VH = inputs.VH;
  const double NH2 = NH * NH;
  const double D = std::exp((NH2 - 1.0) / (m * m * NH2)) / (4.0 * m * m * NH2 * NH2);
  const double G = std::min(1.0, std::min(2.0 * NH * NV / VH, 2.0 * NH * NL / VH));
  return D * G / (4.0 * NL * NV);
}

// The Fresnel term of Cook and Torrance (1982) for refractive index eta at
// c = V·H, and the two ways students mistype it.
double fresnel(SpecularTerm term, double eta, double c) {
  const double g = std::sqrt(std::max(eta * eta + c * c - 1.0, 0.0));
  const double a = g - c, b = g + c;
  if (term == SpecularTerm::CookTorranceFresnelMinusOne) {
    const double lower = c * a - 1.0;
    if (std::abs(lower) < 1e-12) return kNaN;
    return a * a / (b * b) * (1.0 + (c * b - 1.0) * (c * b - 1.0) / (lower * lower));
  }
  const double first = term == SpecularTerm::CookTorranceFresnelLinear ? 2.0 * b + b : 2.0 * b * b;
  const double lower = c * a + 1.0;
  return a * a / first * (1.0 + (c * b - 1.0) * (c * b - 1.0) / (lower * lower));
}

// Schlick's Fresnel tail (1 - V·H)^5, or the full Fresnel term at refractive
// index eta: what Cook-Torrance's base is multiplied by. Neither depends on the roughness.
double fresnel_factor(const ReflectionVariant& variant, const SpecularInputs& inputs, double eta) {
  if (variant.specular == SpecularTerm::CookTorranceSchlick) return std::pow(1.0 - inputs.VH, 5.0);
  return fresnel(variant.specular, eta, inputs.VH);
}

// Cook-Torrance's specular factor from its base and its Fresnel factor; for
// Schlick's the two parts, f0 X + (1 - f0) Y, come back in x and y.
void cook_torrance_parts(const ReflectionVariant& variant, const SpecularInputs& inputs, double base, double factor,
                         double& x, double& y) {
  x = 0;
  y = 0;
  if (std::isnan(base) || base == 0.0) {
    x = base;
    return;
  }
  if (variant.specular == SpecularTerm::CookTorranceSchlick) {
    x = base * (1.0 - factor);  // times f0
    y = base * factor;          // the rest, times 1
    return;
  }
  x = base * factor;
  if (variant.zeroed && inputs.NL <= 0) x = y = 0;
}

// A Phong-like term's specular factor, given its cosine's power: NaN where
// the half vector is undefined, 0 where the highlight is cut at N·L <= 0.
double phong_like_part(const ReflectionVariant& variant, const SpecularInputs& inputs, double power) {
  if (inputs.half_vector_undefined) return kNaN;
  return variant.zeroed && inputs.NL <= 0 ? 0.0 : power;
}

// The specular factor (before ks) with shininess or roughness `n`; for
// Schlick's Cook-Torrance the two parts, f0 X + (1 - f0) Y, come back in x and y.
void specular_parts(const ReflectionVariant& variant, const SpecularInputs& inputs, double n, double f0, double& x,
                    double& y) {
  x = 0;
  y = 0;
  switch (variant.specular) {
    case SpecularTerm::None: return;
    case SpecularTerm::RdotV:
    case SpecularTerm::RdotL:
    case SpecularTerm::NdotR:
    case SpecularTerm::NdotUnnormalizedH:
    case SpecularTerm::NdotH:
    case SpecularTerm::HdotV:
      x = phong_like_part(variant, inputs, std::pow(std::max(inputs.cosine, 0.0), n));
      return;
    default: {
      const double base = cook_torrance_base(inputs, n);
      // The factor is not needed where the base alone decides.
      const double factor = std::isnan(base) || base == 0.0 ? 0.0 : fresnel_factor(variant, inputs, f0);
      cook_torrance_parts(variant, inputs, base, factor, x, y);
      return;
    }
  }
}

double diffuse_part(const ReflectionVariant& variant, const ShadingPoint& point) {
  const double NL = glm::dot(point.N, point.L);
  if (variant.diffuse == DiffuseTerm::NdotL) return std::max(NL, 0.0);
  if (variant.diffuse == DiffuseTerm::RdotL) return std::max(glm::dot(2.0 * NL * point.N - point.L, point.L), 0.0);
  return 0.0;
}

struct Measured {
  double max_error = 0, rms = 0;
  size_t worst = 0, compared = 0, wrong = 0;
};

Measured measure(const ReflectionVariant& variant, const Coefficients& coefficients,
                 const std::vector<ShadingPoint>& points, const std::vector<glm::dvec3>& outputs,
                 const std::vector<bool>& comparable, double tolerance) {
  Measured measured;
  double squares = 0;
  for (size_t p = 0; p < points.size(); ++p) {
    if (!comparable[p]) continue;
    const glm::dvec3 expected = evaluate(variant, coefficients, points[p]);
    if (!std::isfinite(expected.x + expected.y + expected.z)) continue;
    ++measured.compared;
    // Absolute for colours, relative where a mistake makes the values huge.
    double error = 0;
    for (int c = 0; c < 3; ++c)
      error = std::isfinite(outputs[p][c])
                  ? std::max(error, std::abs(outputs[p][c] - expected[c]) / std::max(1.0, std::abs(expected[c])))
                  : std::numeric_limits<double>::infinity();
    if (error > tolerance) ++measured.wrong;
    if (error > measured.max_error || measured.compared == 1) {
      measured.max_error = error;
      measured.worst = p;
    }
    squares += std::isfinite(error) ? error * error : 1e6;
  }
  measured.rms = measured.compared ? std::sqrt(squares / double(measured.compared)) : 0.0;
  return measured;
}

// A usable point as the fits read it: its specular inputs, its diffuse
// factor, and each channel's colour and output, weighted so that residuals
// above 1 are relative, as the errors are measured, and a mistake's huge
// values do not drown the rest.
struct FitPoint {
  SpecularInputs specular;
  double diffuse = 0;
  double colors[3] = {0, 0, 0}, targets[3] = {0, 0, 0};
  double color_squares = 0, color_targets = 0, target_squares = 0;  // Σ over the channels
};

std::vector<FitPoint> fit_points(const ReflectionVariant& variant, const std::vector<ShadingPoint>& points,
                                 const std::vector<glm::dvec3>& outputs, const std::vector<bool>& usable) {
  std::vector<FitPoint> prepared;
  for (size_t p = 0; p < points.size(); ++p) {
    if (!usable[p]) continue;
    FitPoint point;
    point.specular = specular_inputs(variant, points[p]);
    point.diffuse = diffuse_part(variant, points[p]);
    for (int c = 0; c < 3; ++c) {
      const double weight = 1.0 / std::max(1.0, std::abs(outputs[p][c]));
      point.colors[c] = points[p].C[c] * weight;
      point.targets[c] = outputs[p][c] * weight;
      point.color_squares += point.colors[c] * point.colors[c];
      point.color_targets += point.colors[c] * point.targets[c];
      point.target_squares += point.targets[c] * point.targets[c];
    }
    prepared.push_back(point);
  }
  return prepared;
}

struct SpecularPart {
  double x = 0, y = 0;
};

// A search's sums of the rows' constant and diffuse features, which no n
// or f0 changes: formed at its first value, over the points whose specular
// parts were finite there, and used while the same points are.
struct FixedRows {
  std::optional<LeastSquares> sums;
  std::vector<uint8_t> included;
};

// The linear coefficients of `variant` for fixed n and f0 (f0 fitted too for
// Schlick's Cook-Torrance) given each point's specular parts at them, and
// the sum of squared residuals. `fixed`, when given, is the search's.
Coefficients solve_with_parts(const ReflectionVariant& variant, double n, double f0, const std::vector<FitPoint>& points,
                              const SpecularPart* parts, double& residual, FixedRows* fixed = nullptr) {
  const bool schlick = variant.specular == SpecularTerm::CookTorranceSchlick;
  const bool has_specular = variant.specular != SpecularTerm::None;
  const bool has_diffuse = variant.diffuse != DiffuseTerm::None;
  const size_t unknowns = schlick ? 4 : has_specular ? 3 : 2;
  LeastSquares system(unknowns);
  // The three channels of a point share its features, so they enter the
  // normal equations as one weighted row: a fit adds hundreds of thousands.
  auto add_rows = [&](auto unknowns_constant) {
    constexpr size_t kUnknowns = decltype(unknowns_constant)::value;
    auto features_of = [&](const FitPoint& point, const SpecularPart& part, double* features) {
      features[0] = 1.0;
      features[1] = has_diffuse ? point.diffuse : 0.0;
      features[2] = has_specular ? part.x : 0.0;
      features[3] = schlick ? part.y : 0.0;
    };
    if (fixed != nullptr) {
      if (!fixed->sums) {
        fixed->sums.emplace(unknowns);
        fixed->included.assign(points.size(), 0);
        for (size_t p = 0; p < points.size(); ++p) {
          if (!std::isfinite(parts[p].x) || !std::isfinite(parts[p].y)) continue;
          fixed->included[p] = 1;
          double features[4];
          features_of(points[p], parts[p], features);
          fixed->sums->add_fixed_channels<kUnknowns, 2>(features, points[p].color_squares, points[p].color_targets,
                                                        points[p].target_squares);
        }
      }
      LeastSquares trial = *fixed->sums;
      bool same_points = true;
      for (size_t p = 0; p < points.size() && same_points; ++p) {
        const bool finite = std::isfinite(parts[p].x) && std::isfinite(parts[p].y);
        same_points = finite == (fixed->included[p] != 0);
        if (!finite || !same_points) continue;
        double features[4];
        features_of(points[p], parts[p], features);
        trial.add_varying_channels<kUnknowns, 2>(features, points[p].color_squares, points[p].color_targets);
      }
      if (same_points) {
        system = trial;
        return;
      }
    }
    for (size_t p = 0; p < points.size(); ++p) {
      if (!std::isfinite(parts[p].x) || !std::isfinite(parts[p].y)) continue;
      double features[4];
      features_of(points[p], parts[p], features);
      system.add_channels<kUnknowns>(features, points[p].color_squares, points[p].color_targets,
                                     points[p].target_squares);
    }
  };
  if (unknowns == 4) add_rows(std::integral_constant<size_t, 4>{});
  else if (unknowns == 3) add_rows(std::integral_constant<size_t, 3>{});
  else add_rows(std::integral_constant<size_t, 2>{});
  const std::vector<double> solution = system.solve_nonnegative(residual);
  Coefficients coefficients;
  coefficients.ka = solution[0];
  coefficients.kd = solution[1];
  coefficients.n = has_specular ? n : 0;
  if (schlick) {
    // ks f0 X + ks (1 - f0) Y with the unknowns a = ks f0 and b = ks.
    coefficients.ks = solution[3];
    coefficients.f0 = solution[3] > 1e-12 ? std::min(solution[2] / solution[3], 1.0) : 0.0;
  } else if (has_specular) {
    coefficients.ks = solution[2];
    coefficients.f0 = f0;
  }
  return coefficients;
}

Coefficients solve_linear(const ReflectionVariant& variant, double n, double f0, const std::vector<FitPoint>& points,
                          double& residual, FixedRows* fixed = nullptr) {
  std::vector<SpecularPart> parts(points.size());
  for (size_t p = 0; p < points.size(); ++p) specular_parts(variant, points[p].specular, n, f0, parts[p].x, parts[p].y);
  return solve_with_parts(variant, n, f0, points, parts.data(), residual, fixed);
}

VariantFit fit_one(const ReflectionVariant& variant, const std::vector<ShadingPoint>& points,
                   const std::vector<glm::dvec3>& outputs, const std::vector<bool>& usable, double tolerance) {
  const std::vector<FitPoint> prepared = fit_points(variant, points, outputs, usable);
  double residual = 0;
  Coefficients best;
  if (variant.specular == SpecularTerm::None) {
    best = solve_linear(variant, 0, 0, prepared, residual);
  } else if (!is_cook_torrance(variant.specular)) {
    // Shininess: every whole number to 200, then every tenth to 1000, then
    // refined. On the grid each point's power is the last one times its
    // cosine (or cosine^10), not a pow per point and n: the products differ
    // from pow by under 1e-13 relative, which only chooses the bracket; the
    // refinement and the fit itself use pow.
    const size_t count = prepared.size();
    std::vector<double> bases(count), powers(count, 1.0), tenths(count);
    for (size_t p = 0; p < count; ++p) {
      bases[p] = std::max(prepared[p].specular.cosine, 0.0);
      tenths[p] = std::pow(bases[p], 10.0);
    }
    std::vector<SpecularPart> parts(count);
    double best_residual = std::numeric_limits<double>::infinity(), best_n = 1;
    FixedRows fixed;
    for (int n = 1; n <= 1000; n += n < 200 ? 1 : 10) {
      const std::vector<double>& step = n <= 200 ? bases : tenths;
      for (size_t p = 0; p < count; ++p) {
        powers[p] *= step[p];
        parts[p].x = phong_like_part(variant, prepared[p].specular, powers[p]);
      }
      solve_with_parts(variant, n, 0, prepared, parts.data(), residual, &fixed);
      if (residual < best_residual) {
        best_residual = residual;
        best_n = n;
      }
    }
    // The grid's best, with pow, for the refinement to improve on.
    solve_linear(variant, best_n, 0, prepared, best_residual, &fixed);
    auto at = [&](double n) {
      double r = 0;
      solve_linear(variant, n, 0, prepared, r, &fixed);
      return r;
    };
    // The bracket reaches the grid's neighbours on both sides: a step of 10
    // above 200, so a best of 460 brackets [450, 470].
    const double below = best_n > 200 ? 10.0 : 1.0, above = best_n >= 200 ? 10.0 : 1.0;
    const double refined = golden_section_minimum(at, std::max(best_n - below, 0.05), best_n + above, 40);
    best = solve_linear(variant, at(refined) < best_residual ? refined : best_n, 0, prepared, residual);
  } else {
    // Roughness m (and the refractive index of the full Fresnel term) on a grid, then refined.
    const bool schlick = variant.specular == SpecularTerm::CookTorranceSchlick;
    std::vector<double> indices;
    if (schlick) indices.push_back(0);  // unused: Schlick's F0 is solved for
    else
      for (double eta = 1.05; eta < 60; eta *= 1.12) indices.push_back(eta);
    double best_residual = std::numeric_limits<double>::infinity(), best_m = 0.3, best_eta = indices.front();
    // On the grid the base depends only on m and the Fresnel factor only on
    // eta, so each is computed once per point and value, not per pair.
    std::vector<double> roughnesses;
    for (double m = 0.02; m <= 1.0001; m += 0.02) roughnesses.push_back(m);
    const size_t count = prepared.size();
    std::vector<double> bases(roughnesses.size() * count), factors(count);
    for (size_t r = 0; r < roughnesses.size(); ++r)
      for (size_t p = 0; p < count; ++p) bases[r * count + p] = cook_torrance_base(prepared[p].specular, roughnesses[r]);
    std::vector<SpecularPart> parts(count);
    FixedRows fixed;
    for (double eta : indices) {
      for (size_t p = 0; p < count; ++p) factors[p] = fresnel_factor(variant, prepared[p].specular, eta);
      for (size_t r = 0; r < roughnesses.size(); ++r) {
        for (size_t p = 0; p < count; ++p)
          cook_torrance_parts(variant, prepared[p].specular, bases[r * count + p], factors[p], parts[p].x, parts[p].y);
        solve_with_parts(variant, roughnesses[r], eta, prepared, parts.data(), residual, &fixed);
        if (residual < best_residual) {
          best_residual = residual;
          best_m = roughnesses[r];
          best_eta = eta;
        }
      }
    }
    auto at_m = [&](double m) {
      double r = 0;
      solve_linear(variant, m, best_eta, prepared, r, &fixed);
      return r;
    };
    best_m = golden_section_minimum(at_m, std::max(best_m - 0.02, 0.005), best_m + 0.02, 40);
    if (!schlick) {
      // m and the refractive index depend on each other: refine each in turn, in shrinking brackets.
      auto at_eta = [&](double eta) {
        double r = 0;
        solve_linear(variant, best_m, eta, prepared, r, &fixed);
        return r;
      };
      double m_bracket = 0.02, eta_ratio = 1.12;
      for (int round = 0; round < 8; ++round) {
        best_eta = golden_section_minimum(at_eta, std::max(best_eta / eta_ratio, 1.0001), best_eta * eta_ratio, 30);
        best_m = golden_section_minimum(at_m, std::max(best_m - m_bracket, 0.005), best_m + m_bracket, 30);
        m_bracket *= 0.6;
        eta_ratio = 1.0 + (eta_ratio - 1.0) * 0.6;
      }
    }
    best = solve_linear(variant, best_m, best_eta, prepared, residual);
  }
  VariantFit fit;
  fit.variant = variant;
  fit.coefficients = best;
  const Measured measured = measure(variant, best, points, outputs, usable, tolerance);
  fit.max_error = measured.max_error;
  fit.rms_error = measured.rms;
  fit.worst = measured.worst;
  fit.compared = measured.compared;
  fit.wrong = measured.wrong;
  // A non-finite output where the variant is defined is always wrong.
  for (size_t p = 0; p < points.size(); ++p)
    if (!usable[p] && !std::isfinite(outputs[p].x + outputs[p].y + outputs[p].z)) {
      const glm::dvec3 expected = evaluate(variant, best, points[p]);
      if (std::isfinite(expected.x + expected.y + expected.z)) {
        ++fit.wrong;
        ++fit.compared;
        fit.max_error = std::numeric_limits<double>::infinity();
        fit.worst = p;
      }
    }
  return fit;
}

ReflectionVariant variant(const char* model, bool accepted, DiffuseTerm diffuse, SpecularTerm specular, bool zeroed,
                          const char* description) {
  return ReflectionVariant{model, accepted, diffuse, specular, zeroed, description};
}

}  // namespace

LeastSquares::LeastSquares(size_t unknowns) : unknowns_(unknowns) {
  if (unknowns > kMaxUnknowns) throw std::invalid_argument("least squares over more than 4 unknowns");
}

void LeastSquares::add(const double* row, double target) {
  for (size_t i = 0; i < unknowns_; ++i) {
    right_[i] += row[i] * target;
    for (size_t j = i; j < unknowns_; ++j) gram_[i * kMaxUnknowns + j] += row[i] * row[j];
  }
  target_squares_ += target * target;
}

std::vector<double> LeastSquares::solve_nonnegative(double& residual) const {
  double gram[kMaxUnknowns][kMaxUnknowns];
  for (size_t i = 0; i < unknowns_; ++i)
    for (size_t j = 0; j < unknowns_; ++j) gram[i][j] = gram_[std::min(i, j) * kMaxUnknowns + std::max(i, j)];
  // Few unknowns: the best solution of every subset of them, the others held at 0.
  std::vector<double> best(unknowns_, 0.0);
  residual = target_squares_;
  for (unsigned subset = 1; subset < (1u << unknowns_); ++subset) {
    size_t used[kMaxUnknowns];
    size_t k = 0;
    for (size_t u = 0; u < unknowns_; ++u)
      if (subset & (1u << u)) used[k++] = u;
    double matrix[kMaxUnknowns][kMaxUnknowns], solution[kMaxUnknowns];
    for (size_t i = 0; i < k; ++i) {
      solution[i] = right_[used[i]];
      for (size_t j = 0; j < k; ++j) matrix[i][j] = gram[used[i]][used[j]];
    }
    // Gauss-Jordan with partial pivoting; a singular subset is skipped.
    bool singular = false;
    for (size_t column = 0; column < k && !singular; ++column) {
      size_t pivot = column;
      for (size_t row = column + 1; row < k; ++row)
        if (std::abs(matrix[row][column]) > std::abs(matrix[pivot][column])) pivot = row;
      if (std::abs(matrix[pivot][column]) < 1e-14 * (1.0 + std::abs(gram[used[column]][used[column]]))) {
        singular = true;
        break;
      }
      for (size_t j = 0; j < k; ++j) std::swap(matrix[column][j], matrix[pivot][j]);
      std::swap(solution[column], solution[pivot]);
      for (size_t row = 0; row < k; ++row) {
        if (row == column) continue;
        const double factor = matrix[row][column] / matrix[column][column];
        for (size_t j = 0; j < k; ++j) matrix[row][j] -= factor * matrix[column][j];
        solution[row] -= factor * solution[column];
      }
    }
    if (singular) continue;
    double full[kMaxUnknowns] = {};
    bool feasible = true;
    for (size_t i = 0; i < k; ++i) {
      full[used[i]] = solution[i] / matrix[i][i];
      feasible = feasible && full[used[i]] >= 0.0;
    }
    if (!feasible) continue;
    // |A x - t|² = t·t - 2 x·(Aᵀt) + xᵀ(AᵀA)x
    double value = target_squares_;
    for (size_t i = 0; i < unknowns_; ++i) {
      value -= 2.0 * full[i] * right_[i];
      for (size_t j = 0; j < unknowns_; ++j) value += full[i] * gram[i][j] * full[j];
    }
    if (value < residual) {
      residual = value;
      best.assign(full, full + unknowns_);
    }
  }
  residual = std::max(residual, 0.0);
  return best;
}

const std::vector<ReflectionVariant>& reflection_variants() {
  using D = DiffuseTerm;
  using S = SpecularTerm;
  static const std::vector<ReflectionVariant> variants = {
      variant("lambert", true, D::NdotL, S::None, true, "Lambert: C (ka + kd max(N·L, 0))"),
      variant("phong", true, D::NdotL, S::RdotV, true, "Phong: C (ka + kd max(N·L, 0) + ks max(R·V, 0)^n)"),
      variant("blinn_phong", true, D::NdotL, S::NdotH, true, "Blinn-Phong: C (ka + kd max(N·L, 0) + ks max(N·H, 0)^n)"),
      variant("cook_torrance", true, D::NdotL, S::CookTorranceSchlick, true,
              "Cook-Torrance with Schlick's Fresnel term: C (ka + kd max(N·L, 0) + ks D F G / (4 (N·L)(N·V)))"),
      variant("cook_torrance", true, D::NdotL, S::CookTorranceFresnel, true,
              "Cook-Torrance with the full Fresnel term: C (ka + kd max(N·L, 0) + ks D F G / (4 (N·L)(N·V)))"),
      // The mistakes.
      variant("lambert", false, D::RdotL, S::None, true, "a diffuse term max(R·L, 0)"),
      variant("phong", false, D::NdotL, S::RdotL, true, "Phong with (R·L)^n"),
      variant("phong", false, D::NdotL, S::NdotR, true, "Phong with (N·R)^n"),
      variant("phong", false, D::NdotL, S::RdotV, false, "Phong with the highlight kept where N·L <= 0"),
      variant("phong", false, D::RdotL, S::RdotV, true, "Phong with a diffuse term max(R·L, 0)"),
      variant("blinn_phong", false, D::NdotL, S::HdotV, true, "Blinn-Phong with (H·V)^n"),
      variant("blinn_phong", false, D::NdotL, S::NdotUnnormalizedH, true, "Blinn-Phong with H = L + V not normalized"),
      variant("blinn_phong", false, D::NdotL, S::NdotH, false, "Blinn-Phong with the highlight kept where N·L <= 0"),
      variant("cook_torrance", false, D::NdotL, S::CookTorranceFresnelMinusOne, true,
              "Cook-Torrance whose Fresnel term has c(g − c) − 1 in the denominator and no ½"),
      variant("cook_torrance", false, D::NdotL, S::CookTorranceFresnelLinear, true,
              "Cook-Torrance whose Fresnel term has 2(g + c) + (g + c) for 2(g + c)²"),
  };
  return variants;
}

std::vector<ReflectionVariant> accepted_variants(const std::string& model) {
  std::vector<ReflectionVariant> accepted;
  for (const ReflectionVariant& variant : reflection_variants())
    if (variant.accepted && variant.model == model) accepted.push_back(variant);
  return accepted;
}

bool half_vector_defined(const ShadingPoint& point) { return glm::length(point.L + point.V) > 1e-6; }

glm::dvec3 evaluate(const ReflectionVariant& variant, const Coefficients& coefficients, const ShadingPoint& point) {
  double x = 0, y = 0;
  specular_parts(variant, specular_inputs(variant, point), coefficients.n, coefficients.f0, x, y);
  double specular = x;
  if (variant.specular == SpecularTerm::CookTorranceSchlick) specular = coefficients.f0 * x + y;
  const double value = coefficients.ka + coefficients.kd * diffuse_part(variant, point) + coefficients.ks * specular;
  return point.C * value;
}

std::vector<VariantFit> fit_variants(const std::vector<ReflectionVariant>& variants,
                                     const std::vector<ShadingPoint>& points, const std::vector<glm::dvec3>& outputs,
                                     double tolerance) {
  // At the horizon (|N·L| tiny) whether the highlight is cut is a matter of
  // < against <=: those points are not compared.
  std::vector<bool> usable(points.size());
  for (size_t p = 0; p < points.size(); ++p)
    usable[p] = std::isfinite(outputs[p].x + outputs[p].y + outputs[p].z) &&
                std::abs(glm::dot(points[p].N, points[p].L)) > 1e-4;
  std::vector<VariantFit> fits;
  for (const ReflectionVariant& variant : variants) fits.push_back(fit_one(variant, points, outputs, usable, tolerance));
  // What fits: accepted variants before mistakes, then in the order given (the
  // caller lists the simpler and the task's own models first); what does not, by error.
  std::vector<size_t> order(fits.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const bool a_fits = fits[a].max_error <= tolerance, b_fits = fits[b].max_error <= tolerance;
    if (a_fits != b_fits) return a_fits;
    if (a_fits) return fits[a].variant.accepted != fits[b].variant.accepted ? fits[a].variant.accepted : a < b;
    return fits[a].max_error < fits[b].max_error;
  });
  std::vector<VariantFit> sorted;
  for (size_t index : order) sorted.push_back(fits[index]);
  return sorted;
}

std::string describe_coefficients(const ReflectionVariant& variant, const Coefficients& coefficients) {
  char text[160];
  if (variant.specular == SpecularTerm::None) {
    std::snprintf(text, sizeof text, "ka %.3g, kd %.3g", coefficients.ka, coefficients.kd);
  } else if (variant.specular == SpecularTerm::CookTorranceSchlick) {
    std::snprintf(text, sizeof text, "ka %.3g, kd %.3g, ks %.3g, m %.3g, F0 %.3g", coefficients.ka, coefficients.kd,
                  coefficients.ks, coefficients.n, coefficients.f0);
  } else if (is_cook_torrance(variant.specular)) {
    std::snprintf(text, sizeof text, "ka %.3g, kd %.3g, ks %.3g, m %.3g, refractive index %.3g", coefficients.ka,
                  coefficients.kd, coefficients.ks, coefficients.n, coefficients.f0);
  } else {
    std::snprintf(text, sizeof text, "ka %.3g, kd %.3g, ks %.3g, n %.4g", coefficients.ka, coefficients.kd,
                  coefficients.ks, coefficients.n);
  }
  return text;
}

namespace {

// A fixed-seed generator, so every run samples the same points.
class PointRandom {
 public:
  explicit PointRandom(uint64_t seed) : state_(seed ? seed : 0x9E3779B97F4A7C15ull) {}
  double unit() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return static_cast<double>((state_ >> 11) & ((1ull << 53) - 1)) / 9007199254740992.0;
  }
  glm::dvec3 direction() {
    glm::dvec3 value(0.0);
    while (glm::length(value) < 0.1 || glm::length(value) > 1.0)
      value = glm::dvec3(unit(), unit(), unit()) * 2.0 - 1.0;
    return glm::normalize(value);
  }

 private:
  uint64_t state_;
};

// Float-rounded, as the shader receives them.
glm::dvec3 as_float(glm::dvec3 value) { return glm::dvec3(glm::vec3(value)); }

}  // namespace

std::vector<ShadingPoint> shading_points(size_t random_count, uint64_t seed) {
  struct Extreme {
    glm::dvec3 normal, light, view;
    const char* label;
  };
  const double tilt = std::sqrt(0.5);
  const Extreme extremes[] = {
      {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, "light and viewer along the normal"},
      {{0, 0, 1}, {0.9999, 0, -0.0141}, {-0.9999, 0, -0.0141}, "light just below the horizon (N·L < 0)"},
      {{0, 0, 1}, {0.9, 0, -0.4359}, {-0.9, 0, -0.4359}, "light below the horizon, viewer in its mirror direction"},
      {{0, 0, 1}, {tilt, 0, tilt}, {-tilt, 0, tilt}, "viewer in the mirror direction (R·V = 1)"},
      {{0, 0, 1}, {tilt, 0, tilt}, {0, 1, 0.0}, "grazing viewer (N·V = 0)"},
      {{0, 0, 1}, {0, 0, -1}, {0, 0, 1}, "light behind the surface"},
      {{0, 0, 1}, {tilt, 0, tilt}, {tilt, 0, tilt}, "viewer at the light"},
      {{0, 1, 0}, {0.0175, 0.9998, 0}, {0, 0.9998, 0.0175}, "near-normal light and viewer"},
      {{0, 0, 1}, {0.5, 0, 0.866}, {-0.866, 0, 0.5}, "light at 30°, viewer at 60° across"},
  };
  const glm::dvec3 colors[] = {{1, 1, 1}, {1, 0.5, 0.25}};
  std::vector<ShadingPoint> points;
  for (const Extreme& extreme : extremes)
    for (const glm::dvec3& color : colors) {
      ShadingPoint point;
      point.C = color;
      point.N = as_float(glm::normalize(extreme.normal));
      point.L = as_float(glm::normalize(extreme.light));
      point.V = as_float(glm::normalize(extreme.view));
      point.label = extreme.label;
      points.push_back(point);
    }
  PointRandom random(seed);
  for (size_t i = 0; i < random_count; ++i) {
    ShadingPoint point;
    point.C = as_float(glm::dvec3(0.2 + 0.8 * random.unit(), 0.2 + 0.8 * random.unit(), 0.2 + 0.8 * random.unit()));
    point.N = as_float(random.direction());
    point.L = as_float(random.direction());
    // The viewer in front of the surface, as on every pixel drawn.
    glm::dvec3 view = random.direction();
    if (glm::dot(view, point.N) < 0.05) view = glm::normalize(view - (glm::dot(view, point.N) - 0.05 - random.unit()) * point.N);
    point.V = as_float(view);
    points.push_back(point);
  }
  return points;
}

std::vector<ShadingPoint> diffuse_sweep(size_t count) {
  std::vector<ShadingPoint> points;
  const double view_angle = 1.1;  // the viewer 63° off the normal, away from every highlight
  for (size_t i = 0; i < count; ++i) {
    const double angle = (M_PI / 2.0) * double(i) / double(count - 1);  // N·L from 1 down to 0
    ShadingPoint point;
    point.N = {0, 0, 1};
    point.L = as_float({std::sin(angle), 0, std::cos(angle)});
    point.V = as_float({0, std::sin(view_angle), std::cos(view_angle)});
    points.push_back(point);
  }
  return points;
}

std::vector<ShadingPoint> specular_sweep(size_t count) {
  std::vector<ShadingPoint> points;
  const double tilt = std::sqrt(0.5);
  for (size_t i = 0; i < count; ++i) {
    // From the mirror direction of a light at 45° to 45° away from it, in the plane across.
    const double away = (M_PI / 4.0) * double(i) / double(count - 1);
    const glm::dvec3 mirror{-tilt, 0, tilt};
    const glm::dvec3 across{0, 1, 0};
    ShadingPoint point;
    point.N = {0, 0, 1};
    point.L = as_float({tilt, 0, tilt});
    point.V = as_float(glm::normalize(mirror * std::cos(away) + across * std::sin(away)));
    points.push_back(point);
  }
  return points;
}

}  // namespace glint::grade
