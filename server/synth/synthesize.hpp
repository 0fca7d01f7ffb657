#pragma once
// Sensor trajectories of an utterance from a speaker's phoneme targets and a phoneme timeline
// (the paper's §3.2, eq. 4).
//
// Models:
// - paper: exactly as printed. Amplitudes from eq. 1 over the text's phonemes, one dominance per phoneme
//   for all sensors (eqs. 2–3), and eq. 4's unnormalized sum F(t) = sum_p R_p D_p(t).
// - cm: the original Cohen–Massaro blend, normalized by the summed dominance, with a dominance per
//   phoneme and sensor (the speaker's PhonemeTarget::dominance) so that, for instance, a bilabial dominates
//   the lips while the tongue anticipates the next vowel. The silences before the first and after the last
//   segment are segments too, with target zero (rest) and full dominance.
#include <expected>
#include <string>
#include <vector>

#include "synth/dominance.hpp"
#include "synth/speaker.hpp"
#include "synth/timeline.hpp"

namespace fayin::synth {

// fitted: learned from recordings (synth/fitted.hpp); synthesize() refuses it, as it needs the learned parameters.
enum class Model { paper, cm, fitted };

struct SynthesisOptions {
  Model model = Model::cm;
  double fps = 100.0;  // frames per second of the output, > 0
  CoarticulationParams params;
};

struct Trajectories {
  double fps = 0;
  std::vector<double> time_s;         // frame times, i / fps
  std::vector<Pose> displacement_mm;  // synthesized F(t) per frame, relative to rest
  Pose rest_mm = Pose::Zero();        // the speaker's static frame

  std::size_t frame_count() const { return time_s.size(); }
  Pose position_mm(std::size_t frame) const { return rest_mm + displacement_mm[frame]; }
};

struct SynthesisError {
  std::string message;  // lower-case, names what is wrong ("speaker default has no target for 'ng'")
};

// Limits that keep one request bounded.
inline constexpr double kMaxFps = 1000.0;
inline constexpr double kMaxDuration_s = 120.0;
// Ranges of eqs. 2-3's constants that keep every dominance finite and meaningful.
inline constexpr double kMinEpsilon = 0.01;
inline constexpr double kMaxEpsilon = 0.9;
inline constexpr double kMinC = 0.5;
inline constexpr double kMaxC = 8.0;

std::expected<Trajectories, SynthesisError> synthesize(const Timeline& timeline, const Speaker& speaker, const SynthesisOptions& options);

// New text's key times: each segment's t_pk = start + f (end - start) with f its phoneme's key fraction in the
// speaker's targets (0.5, the midpoint, for a phoneme without a target). A recording's own key times are not
// placed: they were measured.
void place_key_times(Timeline& timeline, const Speaker& speaker);

// Eq. 1's |R_p| of a displacement: its Euclidean norm over the x and z columns of every sensor, or all three.
double eq1_norm(const Pose& displacement_mm, NormAxes axes);
// The same over one sensor's row (Eq1Scope::sensor).
double eq1_sensor_norm(const Pose& displacement_mm, int sensor, NormAxes axes);

// The model's name ("paper", "cm", "fitted") and back; nullopt-like failure as an empty expected.
std::string_view to_string(Model m);
std::expected<Model, std::string> parse_model(std::string_view name);

}  // namespace fayin::synth
