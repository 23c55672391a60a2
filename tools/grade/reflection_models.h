// The lecture's reflection models and the mistakes students make in them,
// as formulas over one shading point (C, L, N, V in view space), and their
// coefficients fitted by least squares to what a student's function
// returned. Which variant fits best tells the model a function implements
// and, term by term, which vector it uses where the lecture uses another.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace glint::grade {

// One shading point: the colour and unit vectors a reflection function gets.
struct ShadingPoint {
  glm::dvec3 C{1.0}, L{0, 0, 1}, N{0, 0, 1}, V{0, 0, 1};
  std::string label;  // e.g. "light just below the horizon (N·L < 0)"; "" for random points
};

// What the diffuse term is a function of.
enum class DiffuseTerm { None, NdotL, RdotL };
// What the specular term raises to the power n (or, for Cook-Torrance, which Fresnel term it uses).
enum class SpecularTerm {
  None,
  RdotV,              // Phong: (R·V)^n
  NdotH,              // Blinn-Phong: (N·H)^n
  RdotL,              // (R·L)^n
  NdotR,              // (N·R)^n, which is (N·L)^n
  HdotV,              // (H·V)^n, which is (H·L)^n
  NdotUnnormalizedH,  // (N·(L + V))^n
  CookTorranceSchlick,
  CookTorranceFresnel,          // the full Fresnel term with a refractive index
  CookTorranceFresnelMinusOne,  // c(g − c) − 1 in the second denominator and the ½ dropped
  CookTorranceFresnelLinear,    // 2(g + c) + (g + c) for 2(g + c)²
};

struct ReflectionVariant {
  std::string model;  // the lecture's model it is or is a mistake of: lambert, phong, blinn_phong, cook_torrance
  bool accepted = false;  // the model as the lecture means it (any coefficients)
  DiffuseTerm diffuse = DiffuseTerm::NdotL;
  SpecularTerm specular = SpecularTerm::None;
  bool zeroed = true;  // no specular where N·L <= 0
  std::string description;  // e.g. "Phong: C (ka + kd max(N·L, 0) + ks max(R·V, 0)^n)"
};

struct Coefficients {
  double ka = 0, kd = 0, ks = 0;
  double n = 0;   // shininess; roughness m for Cook-Torrance
  double f0 = 0;  // Schlick's F0, or the refractive index of the full Fresnel term
};

// Least squares over a few non-negative unknowns (the coefficients), kept
// as its normal equations so that many rows cost no memory.
class LeastSquares {
 public:
  static constexpr size_t kMaxUnknowns = 4;
  // Throws std::invalid_argument for more than kMaxUnknowns unknowns.
  explicit LeastSquares(size_t unknowns);
  void add(const double* row, double target);
  // The rows colour_c · features for the channels c at once, with targets
  // t_c: `weight` is Σ colour_c², `weighted_target` Σ colour_c t_c and
  // `target_squares` Σ t_c², so that AᵀA gains weight · features featuresᵀ.
  template <size_t kUnknowns>
  void add_channels(const double* features, double weight, double weighted_target, double target_squares) {
    add_fixed_channels<kUnknowns, kUnknowns>(features, weight, weighted_target, target_squares);
  }
  // add_channels in two parts, for a search that changes only the features
  // from kFixed on: the entries of the first kFixed features alone, added
  // once, and the rest, added per value tried. Together they hold the same
  // sums, formed in the same order, as add_channels gives (which is the
  // first part with every feature fixed).
  template <size_t kUnknowns, size_t kFixed>
  void add_fixed_channels(const double* features, double weight, double weighted_target, double target_squares) {
    static_assert(kFixed <= kUnknowns && kUnknowns <= kMaxUnknowns);
    for (size_t i = 0; i < kFixed; ++i) {
      right_[i] += features[i] * weighted_target;
      const double weighted = weight * features[i];
      for (size_t j = i; j < kFixed; ++j) gram_[i * kMaxUnknowns + j] += weighted * features[j];
    }
    target_squares_ += target_squares;
  }
  template <size_t kUnknowns, size_t kFixed>
  void add_varying_channels(const double* features, double weight, double weighted_target) {
    static_assert(kFixed <= kUnknowns && kUnknowns <= kMaxUnknowns);
    for (size_t i = 0; i < kUnknowns; ++i) {
      if (i >= kFixed) right_[i] += features[i] * weighted_target;
      const double weighted = weight * features[i];
      for (size_t j = i < kFixed ? kFixed : i; j < kUnknowns; ++j) gram_[i * kMaxUnknowns + j] += weighted * features[j];
    }
  }
  // The solution with every unknown >= 0, and its sum of squared residuals.
  std::vector<double> solve_nonnegative(double& residual) const;

 private:
  size_t unknowns_;
  // The upper triangle of AᵀA (the fits add rows by the hundred thousand), and Aᵀt.
  double gram_[kMaxUnknowns * kMaxUnknowns] = {};
  double right_[kMaxUnknowns] = {};
  double target_squares_ = 0;
};

// Golden-section search for the minimum of a one-dimensional function on [low, high].
template <class Function>
double golden_section_minimum(Function value_at, double low, double high, int steps) {
  const double ratio = 0.6180339887498949;  // (sqrt(5) - 1) / 2
  double a = low, b = high;
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  double f1 = value_at(x1), f2 = value_at(x2);
  for (int step = 0; step < steps; ++step) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - ratio * (b - a);
      f1 = value_at(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + ratio * (b - a);
      f2 = value_at(x2);
    }
  }
  return f1 < f2 ? x1 : x2;
}

// Every variant of the lecture's models that the grader tells apart.
const std::vector<ReflectionVariant>& reflection_variants();
// The accepted variants of a model ("phong", ...); empty for an unknown name.
std::vector<ReflectionVariant> accepted_variants(const std::string& model);

// The variant's colour at one point; NaN where the formula is undefined
// (normalize of L + V = 0).
// Whether a point's half vector exists (L + V is not 0).
bool half_vector_defined(const ShadingPoint& point);
glm::dvec3 evaluate(const ReflectionVariant& variant, const Coefficients& coefficients, const ShadingPoint& point);

struct VariantFit {
  ReflectionVariant variant;
  Coefficients coefficients;
  double max_error = 0;  // largest |difference| of a channel (relative above 1) over the points compared
  double rms_error = 0;
  size_t worst = 0;      // index of the point with max_error
  size_t compared = 0;   // points compared (where both sides are defined)
  size_t wrong = 0;      // points whose difference exceeds the tolerance given to fit_variants
};

// Fits each variant's coefficients to `outputs` (one per point; non-finite
// outputs count as wrong everywhere), best first: the variants within
// `tolerance` (accepted ones ahead of mistakes, otherwise in the order
// given), then the others by their largest error.
std::vector<VariantFit> fit_variants(const std::vector<ReflectionVariant>& variants,
                                     const std::vector<ShadingPoint>& points, const std::vector<glm::dvec3>& outputs,
                                     double tolerance);

// "ka 0.3, kd 0.5, ks 0.8, n 50" with what the variant uses.
std::string describe_coefficients(const ReflectionVariant& variant, const Coefficients& coefficients);

// The deterministic points a function check samples: the cases students get
// wrong (light at and just below the horizon, the mirror direction, grazing
// viewers), then random points from a fixed seed with the viewer in front.
std::vector<ShadingPoint> shading_points(size_t random_count, uint64_t seed);

// Two sweeps for toon shading: the light from the normal down to the
// horizon with the viewer far from the highlight (the diffuse response),
// then the viewer away from the mirror direction (the specular response).
std::vector<ShadingPoint> diffuse_sweep(size_t count);
std::vector<ShadingPoint> specular_sweep(size_t count);

}  // namespace glint::grade
