#pragma once
// The `fitted` model: the cm blend (normalized eq. 4, per-phoneme-per-sensor dominance, rest segments
// before and after) whose dominance parameters are learned from recordings by least squares instead of
// being set by eq. 3 alone:
// - per sensor s, rate factors k_before(s), k_after(s) that scale eq. 3's theta_g and theta_d
//   (D = alpha * exp(-k * theta * |tau|^c)): how far a sensor's gestures spread into their neighbours;
// - per phone p and sensor s, the amplitude alpha(p, s) in (0, 1): how strongly p holds that sensor.
// - per phone p, its target T_p: the blend is linear in the targets once the dominance is set, so they are
//   solved for exactly (per sensor and axis, least squares over the training frames), pulled towards the
//   speaker's R_p (the mean of the tokens' key frames) with weight kTargetRidge of the phone's own data: a
//   key frame is an undershot target wherever a neighbour's dominance reaches it, which a whole segment's
//   frames show and one frame does not (the fitting of targets with the dominance is Cohen & Massaro's, 1993,
//   and Beskow's, 2004, "Trainable articulatory control models for visual speech synthesis", Int. J. Speech
//   Technol. 7).
// Fitting is Levenberg–Marquardt on the squared position error of the training frames, with a numeric
// Jacobian and a small ridge pull towards the cm defaults (k = 1, alpha = the speaker's cm dominance capped to
// [0.05, 0.95]) so that parameters the training frames do not constrain stay at the defaults; the targets are solved before it (under the
// defaults) and again after it (under the fitted dominance).
// It must only be scored on frames it was not fitted on: callers split recordings or time spans.
#include <expected>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "synth/synthesize.hpp"

namespace fayin::synth {

struct FittedDominance {
  PerSensor log_rate_before = PerSensor::Zero();        // ln k_before per sensor
  PerSensor log_rate_after = PerSensor::Zero();         // ln k_after per sensor
  std::map<std::string, PerSensor, std::less<>> alpha;  // per phone; phones absent here use the speaker's dominance
  std::map<std::string, Pose, std::less<>> target_mm;   // per phone; phones absent here use the speaker's R_p
};

// Displacements F(t) at the given times (seconds) under the fitted model.
std::expected<std::vector<Pose>, SynthesisError> synthesize_fitted_at(const Timeline& timeline, const Speaker& speaker,
                                                                      const FittedDominance& fitted, const CoarticulationParams& params,
                                                                      std::span<const double> times_s);

// One recording to learn from: its timeline, the recorded displacement from rest at times_s, which frames
// are training frames (weight 1) and which sensors were recorded.
struct FitExample {
  Timeline timeline;
  std::vector<double> time_s;
  std::vector<Pose> displacement_mm;
  std::vector<double> weight;  // 0 or 1 per frame
  std::array<bool, kSensorCount> present{};
};

struct FitSummary {
  FittedDominance fitted;
  double training_rms_before_mm = 0;  // cm defaults and the speaker's targets, training frames
  double training_rms_after_mm = 0;   // the fitted dominance and targets
  int iterations = 0;
  int parameters = 0;
};

inline constexpr int kMaxFitIterations = 25;
inline constexpr double kFitRidge = 0.05;  // weight of the pull towards the defaults, mm per unit parameter
// The targets' pull towards R_p, as a share of the phone's own least-squares weight (the diagonal of its normal
// equations): a phone's solved target is (data + kTargetRidge · R_p) weighted; set before any measurement.
inline constexpr double kTargetRidge = 0.25;

std::expected<FitSummary, SynthesisError> fit_dominance(std::span<const FitExample> examples, const Speaker& speaker,
                                                        const CoarticulationParams& params);

}  // namespace fayin::synth
