#include "synth/fitted.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <set>

namespace fayin::synth {
namespace {

constexpr double kDefaultAlpha = 0.95;
constexpr double kMinDominanceSum = 1e-12;
constexpr double kJacobianStep = 1e-4;

struct Gesture {
  const std::string* phone = nullptr;  // null for rest
  Pose target_mm = Pose::Zero();
  std::array<DominanceShape, kSensorCount> dominance{};
};

double logit(double p) { return std::log(p / (1.0 - p)); }
double logistic(double u) { return 1.0 / (1.0 + std::exp(-u)); }

std::expected<std::vector<Gesture>, SynthesisError> gestures_of(const Timeline& timeline, const Speaker& speaker,
                                                                const FittedDominance& fitted, const CoarticulationParams& params) {
  std::vector<Gesture> out;
  auto rest = [&](double a, double b) {
    Gesture g;
    g.dominance.fill(make_dominance(1.0, a, 0.5 * (a + b), b, params));
    return g;
  };
  const double first = timeline.phonemes.empty() ? timeline.duration_s : timeline.phonemes.front().start_s;
  const double last = timeline.phonemes.empty() ? 0.0 : timeline.phonemes.back().end_s;
  if (first > 0.0) out.push_back(rest(0.0, first));
  for (const TimedPhoneme& seg : timeline.phonemes) {
    auto it = speaker.targets.find(seg.phoneme);
    if (it == speaker.targets.end())
      return std::unexpected(SynthesisError{"speaker " + speaker.id + " has no target for '" + seg.phoneme + "'"});
    auto a = fitted.alpha.find(seg.phoneme);
    auto t = fitted.target_mm.find(seg.phoneme);
    Gesture g;
    g.phone = &seg.phoneme;
    g.target_mm = t != fitted.target_mm.end() ? t->second : it->second.displacement_mm;
    for (int s = 0; s < kSensorCount; ++s) {
      const double alpha = a != fitted.alpha.end() ? a->second(s) : it->second.dominance(s);
      DominanceShape d = make_dominance(alpha, seg.start_s, seg.key_s, seg.end_s, params);  // eqs. 2–3
      d.theta_before *= std::exp(fitted.log_rate_before(s));
      d.theta_after *= std::exp(fitted.log_rate_after(s));
      g.dominance[static_cast<std::size_t>(s)] = d;
    }
    out.push_back(g);
  }
  if (last < timeline.duration_s) out.push_back(rest(last, timeline.duration_s));
  return out;
}

Pose blend(const std::vector<Gesture>& gestures, double t_s) {
  Pose numerator = Pose::Zero();
  PerSensor denominator = PerSensor::Zero();
  for (const Gesture& g : gestures) {
    for (int s = 0; s < kSensorCount; ++s) {
      const double d = dominance_at(g.dominance[static_cast<std::size_t>(s)], t_s);
      numerator.row(s) += d * g.target_mm.row(s);
      denominator(s) += d;
    }
  }
  for (int s = 0; s < kSensorCount; ++s) {
    if (denominator(s) > kMinDominanceSum)
      numerator.row(s) /= denominator(s);  // eq. 4, normalized
    else
      numerator.row(s).setZero();
  }
  return numerator;
}

// The parameter vector: ln k_before (7), ln k_after (7), logit alpha per fitted phone (7 each).
struct Layout {
  std::vector<std::string> phones;
  int size() const { return 2 * kSensorCount + kSensorCount * static_cast<int>(phones.size()); }
  int alpha_index(std::size_t phone, int sensor) const { return 2 * kSensorCount + kSensorCount * static_cast<int>(phone) + sensor; }
};

FittedDominance unpack(const Layout& layout, const Eigen::VectorXd& p) {
  FittedDominance f;
  f.log_rate_before = p.segment<kSensorCount>(0);
  f.log_rate_after = p.segment<kSensorCount>(kSensorCount);
  for (std::size_t i = 0; i < layout.phones.size(); ++i) {
    PerSensor a;
    for (int s = 0; s < kSensorCount; ++s) a(s) = logistic(p(layout.alpha_index(i, s)));
    f.alpha[layout.phones[i]] = a;
  }
  return f;
}

// The targets of the given phones that minimise the training frames' squared error under f's dominance, pulled
// towards the speaker's R_p (kTargetRidge): per sensor the normal equations over the phones' blend weights
// w_p(t) = sum of D over p's gestures / sum of every D (rest gestures hold 0), one right-hand side per axis.
std::expected<std::map<std::string, Pose, std::less<>>, SynthesisError> solve_targets(std::span<const FitExample> examples,
                                                                                      const Speaker& speaker, const FittedDominance& f,
                                                                                      const CoarticulationParams& params,
                                                                                      const std::vector<std::string>& phones) {
  const auto count = static_cast<Eigen::Index>(phones.size());
  std::map<std::string_view, Eigen::Index> index;
  for (Eigen::Index p = 0; p < count; ++p) index[phones[static_cast<std::size_t>(p)]] = p;
  std::vector<Eigen::MatrixXd> normal(kSensorCount, Eigen::MatrixXd::Zero(count, count));
  std::vector<Eigen::MatrixXd> rhs(kSensorCount, Eigen::MatrixXd::Zero(count, kAxisCount));
  Eigen::VectorXd w(count);
  for (const FitExample& ex : examples) {
    auto gestures = gestures_of(ex.timeline, speaker, f, params);
    if (!gestures) return std::unexpected(gestures.error());
    for (std::size_t i = 0; i < ex.time_s.size(); ++i) {
      if (ex.weight[i] <= 0) continue;
      for (int s = 0; s < kSensorCount; ++s) {
        if (!ex.present[static_cast<std::size_t>(s)]) continue;
        w.setZero();
        double total = 0.0;
        for (const Gesture& g : *gestures) {
          const double d = dominance_at(g.dominance[static_cast<std::size_t>(s)], ex.time_s[i]);
          total += d;
          if (g.phone == nullptr) continue;
          if (auto it = index.find(*g.phone); it != index.end()) w(it->second) += d;
        }
        if (total <= kMinDominanceSum) continue;
        w /= total;
        normal[static_cast<std::size_t>(s)] += w * w.transpose();
        rhs[static_cast<std::size_t>(s)] += w * ex.displacement_mm[i].row(s);
      }
    }
  }
  std::map<std::string, Pose, std::less<>> out;
  std::vector<Eigen::MatrixXd> solved(kSensorCount);
  for (int s = 0; s < kSensorCount; ++s) {
    Eigen::MatrixXd a = normal[static_cast<std::size_t>(s)];
    Eigen::MatrixXd b = rhs[static_cast<std::size_t>(s)];
    for (Eigen::Index p = 0; p < count; ++p) {
      const double pull = kTargetRidge * a(p, p) + 1e-9;  // a phone this sensor never sees keeps R_p
      a(p, p) += pull;
      b.row(p) += pull * speaker.targets.at(phones[static_cast<std::size_t>(p)]).displacement_mm.row(s);
    }
    solved[static_cast<std::size_t>(s)] = a.ldlt().solve(b);
  }
  for (Eigen::Index p = 0; p < count; ++p) {
    Pose t = speaker.targets.at(phones[static_cast<std::size_t>(p)]).displacement_mm;
    for (int s = 0; s < kSensorCount; ++s) t.row(s) = solved[static_cast<std::size_t>(s)].row(p);
    out[phones[static_cast<std::size_t>(p)]] = t;
  }
  return out;
}

}  // namespace

std::expected<std::vector<Pose>, SynthesisError> synthesize_fitted_at(const Timeline& timeline, const Speaker& speaker,
                                                                      const FittedDominance& fitted, const CoarticulationParams& params,
                                                                      std::span<const double> times_s) {
  auto gestures = gestures_of(timeline, speaker, fitted, params);
  if (!gestures) return std::unexpected(gestures.error());
  std::vector<Pose> out;
  out.reserve(times_s.size());
  for (double t : times_s) out.push_back(blend(*gestures, t));
  return out;
}

std::expected<FitSummary, SynthesisError> fit_dominance(std::span<const FitExample> examples, const Speaker& speaker,
                                                        const CoarticulationParams& params) {
  Layout layout;
  std::set<std::string> phones;
  for (const FitExample& ex : examples) {
    for (const TimedPhoneme& seg : ex.timeline.phonemes) {
      // Only phones with a training frame inside their segment are fitted; the others keep the defaults.
      for (std::size_t f = 0; f < ex.time_s.size(); ++f) {
        if (ex.weight[f] > 0 && ex.time_s[f] >= seg.start_s && ex.time_s[f] < seg.end_s) {
          phones.insert(seg.phoneme);
          break;
        }
      }
    }
  }
  layout.phones.assign(phones.begin(), phones.end());
  const int n = layout.size();
  Eigen::VectorXd p0 = Eigen::VectorXd::Zero(n);
  // The amplitudes start from (and are pulled towards) the speaker's cm dominance, capped at kDefaultAlpha.
  for (std::size_t i = 0; i < layout.phones.size(); ++i)
    for (int s = 0; s < kSensorCount; ++s)
      p0(layout.alpha_index(i, s)) =
          logit(std::clamp(speaker.targets.at(layout.phones[i]).dominance(s), 1.0 - kDefaultAlpha, kDefaultAlpha));

  std::map<std::string, Pose, std::less<>> targets;  // the residuals' targets: none (the speaker's R_p) at first

  // Training residuals (mm) followed by the ridge terms.
  auto residuals = [&](const Eigen::VectorXd& p) -> std::expected<Eigen::VectorXd, SynthesisError> {
    FittedDominance f = unpack(layout, p);
    f.target_mm = targets;
    std::vector<double> r;
    for (const FitExample& ex : examples) {
      auto pred = synthesize_fitted_at(ex.timeline, speaker, f, params, ex.time_s);
      if (!pred) return std::unexpected(pred.error());
      for (std::size_t i = 0; i < ex.time_s.size(); ++i) {
        if (ex.weight[i] <= 0) continue;
        for (int s = 0; s < kSensorCount; ++s) {
          if (!ex.present[static_cast<std::size_t>(s)]) continue;
          for (int a = 0; a < kAxisCount; ++a) r.push_back((*pred)[i](s, a) - ex.displacement_mm[i](s, a));
        }
      }
    }
    Eigen::VectorXd out(static_cast<Eigen::Index>(r.size()) + n);
    for (std::size_t i = 0; i < r.size(); ++i) out(static_cast<Eigen::Index>(i)) = r[i];
    out.tail(n) = kFitRidge * (p - p0);
    return out;
  };
  auto rms_of = [&](const Eigen::VectorXd& r) {
    const Eigen::Index m = r.size() - n;
    return m > 0 ? std::sqrt(r.head(m).squaredNorm() / static_cast<double>(m)) : 0.0;
  };

  Eigen::VectorXd p = p0;
  auto r = residuals(p);
  if (!r) return std::unexpected(r.error());
  FitSummary summary;
  summary.parameters = n;
  summary.training_rms_before_mm = rms_of(*r);
  if (r->size() == n) return std::unexpected(SynthesisError{"fit: no training frames"});
  // The targets under the fit's starting dominance, held while the dominance is fitted.
  {
    auto solved = solve_targets(examples, speaker, unpack(layout, p0), params, layout.phones);
    if (!solved) return std::unexpected(solved.error());
    targets = std::move(*solved);
  }
  r = residuals(p);
  if (!r) return std::unexpected(r.error());
  double cost = r->squaredNorm();
  double mu = 1e-2;
  Eigen::MatrixXd jacobian(r->size(), n);
  for (int it = 0; it < kMaxFitIterations; ++it) {
    summary.iterations = it + 1;
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd q = p;
      q(k) += kJacobianStep;
      auto rq = residuals(q);
      if (!rq) return std::unexpected(rq.error());
      jacobian.col(k) = (*rq - *r) / kJacobianStep;
    }
    const Eigen::MatrixXd jtj = jacobian.transpose() * jacobian;
    const Eigen::VectorXd jtr = jacobian.transpose() * *r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += mu * (jtj.diagonal().array() + 1e-9).matrix();
      const Eigen::VectorXd step = a.ldlt().solve(-jtr);
      const Eigen::VectorXd candidate = p + step;
      auto rc = residuals(candidate);
      if (!rc) return std::unexpected(rc.error());
      const double c = rc->squaredNorm();
      if (c < cost) {
        const double gain = (cost - c) / cost;
        p = candidate;
        *r = std::move(*rc);
        cost = c;
        mu = std::max(mu / 3.0, 1e-7);
        improved = true;
        if (gain < 1e-5) it = kMaxFitIterations;  // converged
      } else {
        mu *= 4.0;
      }
    }
    if (!improved) break;
  }
  summary.fitted = unpack(layout, p);
  auto solved = solve_targets(examples, speaker, summary.fitted, params, layout.phones);
  if (!solved) return std::unexpected(solved.error());
  summary.fitted.target_mm = targets = std::move(*solved);
  r = residuals(p);
  if (!r) return std::unexpected(r.error());
  summary.training_rms_after_mm = rms_of(*r);
  return summary;
}

}  // namespace fayin::synth
