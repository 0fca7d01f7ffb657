#include "synth/synthesize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace fayin::synth {
namespace {

// One segment of the blend: its target and its dominance per sensor.
struct Gesture {
  Pose target_mm = Pose::Zero();
  std::array<DominanceShape, kSensorCount> dominance{};
};

// Below this summed dominance the cm blend holds the rest pose instead of dividing by ~0; it only matters
// far (seconds) from every key time, where nothing is being articulated.
constexpr double kMinDominanceSum = 1e-12;
// A dominance below this is left out of the blend: its weight next to any other (>= epsilon at a
// segment boundary) is below 1e-8, far under a micrometre.
constexpr double kNegligibleDominance = 1e-9;

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::expected<void, SynthesisError> check(const Timeline& timeline, const SynthesisOptions& options) {
  if (!(options.fps > 0.0) || options.fps > kMaxFps)
    return std::unexpected(SynthesisError{"fps " + number(options.fps) + " outside (0, " + number(kMaxFps) + "]"});
  if (!(options.params.epsilon >= kMinEpsilon && options.params.epsilon <= kMaxEpsilon))
    return std::unexpected(SynthesisError{"epsilon " + number(options.params.epsilon) + " outside [" + number(kMinEpsilon) + ", " +
                                          number(kMaxEpsilon) + "]"});
  if (!(options.params.c >= kMinC && options.params.c <= kMaxC))
    return std::unexpected(SynthesisError{"c " + number(options.params.c) + " outside [" + number(kMinC) + ", " + number(kMaxC) + "]"});
  if (!(timeline.duration_s > 0.0) || timeline.duration_s > kMaxDuration_s)
    return std::unexpected(SynthesisError{"clip of " + number(timeline.duration_s) + " s outside (0, " + number(kMaxDuration_s) +
                                          "] s: shorten the text or speak it faster"});
  double previous_end = 0.0;
  for (const TimedPhoneme& p : timeline.phonemes) {
    const bool ordered = p.start_s >= previous_end - 1e-9 && p.start_s < p.end_s && p.key_s >= p.start_s && p.key_s <= p.end_s &&
                         p.end_s <= timeline.duration_s + 1e-9;
    if (!ordered) return std::unexpected(SynthesisError{"timeline segment '" + p.phoneme + "' is out of order or empty"});
    previous_end = p.end_s;
  }
  return {};
}

std::vector<Gesture> paper_gestures(const Timeline& timeline, const std::vector<const PhonemeTarget*>& targets,
                                    const CoarticulationParams& params) {
  // Eq. 1's amplitudes: per sensor s, alpha[s][p]; with one scope per phoneme every sensor shares them.
  std::array<std::vector<double>, kSensorCount> alpha;
  for (int s = 0; s < kSensorCount; ++s) {
    if (params.eq1_scope == Eq1Scope::phoneme && s > 0) {
      alpha[static_cast<std::size_t>(s)] = alpha[0];
      continue;
    }
    std::vector<double> norms;
    for (const PhonemeTarget* t : targets)
      norms.push_back(params.eq1_scope == Eq1Scope::phoneme ? eq1_norm(t->displacement_mm, params.eq1_axes)
                                                            : eq1_sensor_norm(t->displacement_mm, s, params.eq1_axes));
    alpha[static_cast<std::size_t>(s)] = paper_amplitudes(norms);  // eq. 1
  }
  std::vector<Gesture> gestures;
  for (std::size_t p = 0; p < targets.size(); ++p) {
    const TimedPhoneme& seg = timeline.phonemes[p];
    Gesture g;
    g.target_mm = targets[p]->displacement_mm;
    for (int s = 0; s < kSensorCount; ++s)
      g.dominance[s] = make_dominance(alpha[static_cast<std::size_t>(s)][p], seg.start_s, seg.key_s, seg.end_s, params);  // eqs. 2–3
    gestures.push_back(g);
  }
  return gestures;
}

Gesture rest_gesture(double start_s, double end_s, const CoarticulationParams& params) {
  Gesture g;
  g.dominance.fill(make_dominance(1.0, start_s, 0.5 * (start_s + end_s), end_s, params));
  return g;
}

std::vector<Gesture> cm_gestures(const Timeline& timeline, const std::vector<const PhonemeTarget*>& targets,
                                 const CoarticulationParams& params) {
  std::vector<Gesture> gestures;
  const double first_start = timeline.phonemes.empty() ? timeline.duration_s : timeline.phonemes.front().start_s;
  const double last_end = timeline.phonemes.empty() ? 0.0 : timeline.phonemes.back().end_s;
  if (first_start > 0.0) gestures.push_back(rest_gesture(0.0, first_start, params));
  for (std::size_t p = 0; p < targets.size(); ++p) {
    const TimedPhoneme& seg = timeline.phonemes[p];
    Gesture g;
    g.target_mm = targets[p]->displacement_mm;
    for (int s = 0; s < kSensorCount; ++s)
      g.dominance[s] = make_dominance(targets[p]->dominance(s), seg.start_s, seg.key_s, seg.end_s, params);
    gestures.push_back(g);
  }
  if (last_end < timeline.duration_s) gestures.push_back(rest_gesture(last_end, timeline.duration_s, params));
  return gestures;
}

// The time after (before) the key beyond which a dominance is below kNegligibleDominance.
double support_s(double alpha, double theta, double c) {
  if (alpha <= kNegligibleDominance) return 0.0;
  return std::pow(std::log(alpha / kNegligibleDominance) / theta, 1.0 / c);
}

// Frames [first, last] where any of the gesture's dominances is above kNegligibleDominance; empty when
// first > last.
std::pair<std::size_t, std::size_t> support_frames(const Gesture& g, double fps, std::size_t frames) {
  double begin_s = std::numeric_limits<double>::infinity();
  double end_s = -begin_s;
  for (const DominanceShape& d : g.dominance) {
    begin_s = std::min(begin_s, d.key_s - support_s(d.alpha, d.theta_before, d.c));
    end_s = std::max(end_s, d.key_s + support_s(d.alpha, d.theta_after, d.c));
  }
  const double first = std::max(0.0, std::ceil(begin_s * fps));
  const double last = std::min(static_cast<double>(frames) - 1.0, std::floor(end_s * fps));
  if (last < first) return {1, 0};
  return {static_cast<std::size_t>(first), static_cast<std::size_t>(last)};
}

// Eq. 4 accumulated gesture by gesture over each gesture's support, so the cost grows with the clip's
// length rather than with its length times its number of phonemes.
std::vector<Pose> blend(const std::vector<Gesture>& gestures, Model model, double fps, std::size_t frames) {
  std::vector<Pose> numerator(frames, Pose::Zero());
  std::vector<PerSensor> denominator(model == Model::cm ? frames : 0, PerSensor::Zero());
  for (const Gesture& g : gestures) {
    const auto [first, last] = support_frames(g, fps, frames);
    for (std::size_t i = first; i <= last && first <= last; ++i) {
      const double t = static_cast<double>(i) / fps;
      if (model == Model::paper) {
        numerator[i] += g.target_mm * dominance_at(g.dominance[0], t);  // eq. 4
        continue;
      }
      for (int s = 0; s < kSensorCount; ++s) {
        const double d = dominance_at(g.dominance[s], t);
        numerator[i].row(s) += d * g.target_mm.row(s);
        denominator[i](s) += d;
      }
    }
  }
  if (model == Model::paper) return numerator;
  for (std::size_t i = 0; i < frames; ++i) {
    for (int s = 0; s < kSensorCount; ++s) {
      if (denominator[i](s) > kMinDominanceSum)
        numerator[i].row(s) /= denominator[i](s);  // eq. 4, normalized
      else
        numerator[i].row(s).setZero();
    }
  }
  return numerator;
}

}  // namespace

std::expected<Trajectories, SynthesisError> synthesize(const Timeline& timeline, const Speaker& speaker, const SynthesisOptions& options) {
  if (auto ok = check(timeline, options); !ok) return std::unexpected(ok.error());
  if (options.model == Model::fitted)
    return std::unexpected(SynthesisError{"model fitted needs parameters learned from recordings (fayin eval --model fitted)"});
  std::vector<const PhonemeTarget*> targets;
  for (const TimedPhoneme& seg : timeline.phonemes) {
    auto it = speaker.targets.find(seg.phoneme);
    if (it == speaker.targets.end())
      return std::unexpected(SynthesisError{"speaker " + speaker.id + " has no target for '" + seg.phoneme + "'"});
    targets.push_back(&it->second);
  }
  const bool paper = options.model == Model::paper;
  const std::vector<Gesture> gestures =
      paper ? paper_gestures(timeline, targets, options.params) : cm_gestures(timeline, targets, options.params);
  Trajectories out;
  out.fps = options.fps;
  out.rest_mm = speaker.rest_mm;
  const auto frames = static_cast<std::size_t>(std::floor(timeline.duration_s * options.fps + 1e-9)) + 1;
  out.time_s.reserve(frames);
  for (std::size_t i = 0; i < frames; ++i) out.time_s.push_back(static_cast<double>(i) / options.fps);
  out.displacement_mm = blend(gestures, options.model, options.fps, frames);
  for (std::size_t i = 0; i < frames; ++i) {
    if (!out.displacement_mm[i].allFinite())
      return std::unexpected(SynthesisError{"synthesis produced a non-finite position at " + number(out.time_s[i]) + " s"});
  }
  return out;
}

double eq1_norm(const Pose& displacement_mm, NormAxes axes) {
  if (axes == NormAxes::xyz) return displacement_mm.norm();
  return std::sqrt(displacement_mm.col(0).squaredNorm() + displacement_mm.col(2).squaredNorm());
}

void place_key_times(Timeline& timeline, const Speaker& speaker) {
  for (TimedPhoneme& p : timeline.phonemes) {
    const auto target = speaker.targets.find(p.phoneme);
    const double fraction = target == speaker.targets.end() ? 0.5 : std::clamp(target->second.key_fraction, 0.0, 1.0);
    p.key_s = p.start_s + fraction * (p.end_s - p.start_s);
  }
}

double eq1_sensor_norm(const Pose& displacement_mm, int sensor, NormAxes axes) {
  if (axes == NormAxes::xyz) return displacement_mm.row(sensor).norm();
  return std::hypot(displacement_mm(sensor, 0), displacement_mm(sensor, 2));
}

std::string_view to_string(Model m) {
  switch (m) {
    case Model::paper: return "paper";
    case Model::cm: return "cm";
    case Model::fitted: return "fitted";
  }
  return "cm";
}

std::expected<Model, std::string> parse_model(std::string_view name) {
  if (name == "paper") return Model::paper;
  if (name == "cm") return Model::cm;
  if (name == "fitted") return Model::fitted;
  return std::unexpected("model '" + std::string(name) + "' is not one of paper, cm, fitted");
}

std::string_view to_string(Provenance p) { return p == Provenance::estimate ? "estimate" : "recording"; }

}  // namespace fayin::synth
