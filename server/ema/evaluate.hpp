#pragma once
// RMS evaluation (paper eq. 5): synthesize each stored recording from the speaker's targets with the
// recording's own label times (segment start and end from the labels, key time = the recorded key frame),
// and compare with the recorded displacement from that recording's static frame, per sensor and axis, in
// mm, over every frame of the recording. Sensors the recording lacks are excluded.
//
// The fitted model is always scored on frames it was not fitted on: with two or more recordings,
// leave-one-recording-out; with one, 2-fold cross-validation over alternate label segments (the frames of
// even-numbered speech segments, and the silence after them, are one fold; odd-numbered the other).
#include <expected>
#include <string>
#include <vector>

#include "ema/recording.hpp"
#include "synth/fitted.hpp"
#include "synth/synthesize.hpp"

namespace fayin::ema {

// The recording's speech segments (those with a key frame) as a synthesis timeline.
synth::Timeline timeline_of(const Recording& r);

struct UtteranceRms {
  std::string name;
  synth::Pose rms_mm = synth::Pose::Zero();  // per sensor and axis; meaningful where present and axis_present
  SensorMask present{};
  std::array<bool, synth::kAxisCount> axis_present{};
  double pooled_mm = 0;  // RMS over the present sensors' x and z (the paper's axes)
  std::size_t frames = 0;
};

struct Evaluation {
  synth::Model model = synth::Model::cm;
  std::string split;  // how fitted was held out; "none (targets and times from the same recordings)" otherwise
  std::vector<UtteranceRms> utterances;
  std::vector<std::vector<synth::Pose>> predicted_mm;  // per recording, per frame (displacement)
  std::vector<synth::FittedDominance> fitted;          // per fold (fitted only)
  double mean_mm = 0, min_mm = 0, max_mm = 0;          // over utterances' pooled RMS
  double cell_min_mm = 0, cell_max_mm = 0;             // over every sensor x axis cell
};

// Recorded displacement (position - static) per frame.
std::vector<synth::Pose> recorded_displacement(const Recording& r);

std::expected<Evaluation, synth::SynthesisError> evaluate(const std::vector<Recording>& recordings, const synth::Speaker& speaker,
                                                          synth::Model model, const synth::CoarticulationParams& params);

// Dominance functions of every speech segment of r for one sensor at the recording's frame times (for the
// paper's Fig. 3): one vector per segment, under the given model.
std::vector<std::vector<double>> dominance_curves(const Recording& r, const synth::Speaker& speaker, synth::Model model,
                                                  const synth::FittedDominance* fitted, const synth::CoarticulationParams& params,
                                                  int sensor);

}  // namespace fayin::ema
