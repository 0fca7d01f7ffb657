#include "synth/dominance.hpp"

#include <algorithm>
#include <cmath>

namespace fayin::synth {
namespace {

// A segment shorter than this is treated as this long when solving eq. 3, so theta stays finite.
constexpr double kMinHalfWidth_s = 1e-4;
// Past this exponent exp(-x) is below 1e-299: returned as 0 without calling exp, whose underflow path is slow
// (10 % of `fayin eval --model fitted` in perf). Every blend treats a dominance sum below 1e-12 as none, and a term
// below 1e-299 changes no sum above it.
constexpr double kUnderflowExponent = 690.0;

}  // namespace

double solve_theta(double alpha, double epsilon, double dt_s, double c) {
  const double width = std::pow(std::max(std::abs(dt_s), kMinHalfWidth_s), c);
  const double ratio = std::max(alpha / epsilon, kMinRateRatio);  // eq. 3, floored (continuous in alpha)
  return std::log(ratio) / width;
}

DominanceShape make_dominance(double alpha, double start_s, double key_s, double end_s, const CoarticulationParams& params) {
  DominanceShape d;
  d.alpha = alpha;
  d.key_s = key_s;
  d.c = params.c;
  d.theta_before = solve_theta(alpha, params.epsilon, key_s - start_s, params.c);  // eq. 3, theta_g
  d.theta_after = solve_theta(alpha, params.epsilon, end_s - key_s, params.c);     // eq. 3, theta_d
  return d;
}

double dominance_at(const DominanceShape& d, double t_s) {
  const double tau = d.key_s - t_s;                                  // eq. 2
  const double theta = tau <= 0.0 ? d.theta_after : d.theta_before;  // theta_d after, theta_g before
  const double a = std::abs(tau);
  const double exponent = theta * (d.c == 2.0 ? a * a : std::pow(a, d.c));  // the paper's c = 2 without pow
  if (exponent > kUnderflowExponent) return 0.0;
  return d.alpha * std::exp(-exponent);
}

std::optional<Eq1Scope> parse_eq1_scope(std::string_view name) {
  if (name == "phoneme") return Eq1Scope::phoneme;
  if (name == "sensor") return Eq1Scope::sensor;
  return std::nullopt;
}

std::optional<NormAxes> parse_norm_axes(std::string_view name) {
  if (name == "xz") return NormAxes::xz;
  if (name == "xyz") return NormAxes::xyz;
  return std::nullopt;
}

std::vector<double> paper_amplitudes(std::span<const double> norms_mm) {
  std::vector<double> alpha(norms_mm.size(), 1.0);
  const double max_norm = norms_mm.empty() ? 0.0 : *std::ranges::max_element(norms_mm);
  if (max_norm <= 0.0) return alpha;
  for (std::size_t p = 0; p < norms_mm.size(); ++p) {
    if (norms_mm[p] != max_norm) alpha[p] = (max_norm - norms_mm[p]) / max_norm;  // eq. 1
  }
  return alpha;
}

}  // namespace fayin::synth
