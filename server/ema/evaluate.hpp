#pragma once
// RMS evaluation (paper eq. 5): synthesize each stored recording from the speaker's targets with the
// recording's own label times (segment start and end from the labels, key time = the recorded key frame),
// and compare with the recorded displacement from that recording's static frame, per sensor and axis, in
// mm, over every frame of the recording. Sensors the recording lacks are excluded.
//
// Two protocols (docs/ema.md "Evaluation"):
// - in sample, as the paper: the speaker's targets (from every segment) and each segment's recorded key time;
//   paper and cm only.
// - held out: folds (with two or more recordings, leave-one-recording-out; with one, 2-fold over its speech
//   segments, SegmentSplit: a segment's frames and the silence after it go with it). Per fold the speaker is rebuilt from the training
//   segments alone (R_p = mean over their tokens of key - static; with recordings held out, the rest frame is the training recordings' mean
//   static frame), a held-out segment's key time is start + f_p (end - start) with f_p the phone's median key fraction over its training
//   tokens (0.5 for a phone with none), and fitted learns its dominance on the training frames only. A held-out segment whose phone has no
//   training token is left out of the blend (dominance 0: its segment follows its neighbours) and its frames are not
//   scored: Evaluation::unscored lists them.
#include <expected>
#include <map>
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
  std::size_t speech_frames = 0;  // of the scored frames, those inside a speech segment (the rest are silence)
  double speech_pooled_mm = 0;    // pooled RMS over those alone
};

enum class Protocol { in_sample, held_out };
std::string_view to_string(Protocol p);  // "in-sample", "held-out"

// What a held-out evaluation predicts in place of the model's forecast, to put its figures in context
// (docs/ema.md "Bounds"); the same folds and scored frames either way:
// - rest: no movement (every held-out frame at the fold's rest frame), what any model has to beat;
// - own_key_poses: paper or cm with every segment's target its own recorded key pose (key - static) and its key
//   time its own recorded key frame. It reads the held-out data on purpose: the error left is the blend's, not
//   the targets'.
enum class Reference { none, rest, own_key_poses };
std::string_view to_string(Reference r);  // "none", "rest", "own-key-poses"

// How one recording's speech segments are dealt to the two folds (held out, a single recording):
// - by_phone (the default): each phone's tokens alternate between the folds, in order, the first token of the
//   n-th phone met going to fold n mod 2. Every phone met twice or more is then in both folds' training data,
//   so its held-out tokens are scored: fsew0_001 has 6 such segments (s, z, @ twice each), F01 17.
// - alternate: even-numbered segments one fold, odd-numbered the other (the first split, kept to compare):
//   it scores only the phones whose tokens happen to fall in both parities (fsew0_001: the two /s/).
// A silence goes with the segment before it (the leading silence with the first).
enum class SegmentSplit { by_phone, alternate };
std::string_view to_string(SegmentSplit s);  // "by-phone", "alternate"

// What one fold learned from its training segments.
struct Fold {
  synth::Speaker speaker;                                   // targets (and, recordings held out, rest) from training only
  std::map<std::string, double, std::less<>> key_fraction;  // per phone: median (key - start) / (end - start)
  synth::FittedDominance fitted;                            // fitted only
};

struct Evaluation {
  synth::Model model = synth::Model::cm;
  Protocol protocol = Protocol::in_sample;
  Reference reference = Reference::none;
  SegmentSplit segment_split = SegmentSplit::by_phone;
  std::string split;  // how the data were split, in prose
  std::vector<UtteranceRms> utterances;
  std::vector<std::vector<synth::Pose>> predicted_mm;  // per recording, per frame (displacement)
  std::vector<synth::Timeline> timelines;              // per recording, with the key times it was predicted with
  std::vector<Fold> folds;                             // held out only
  std::vector<std::vector<int>> segment_fold;          // held out: per recording, the fold holding out each timeline segment
  std::vector<std::string> unscored;                   // held-out phones with no training token: "zh (2 segments)"
  std::size_t unscored_frames = 0;
  double mean_mm = 0, min_mm = 0, max_mm = 0;  // over utterances' pooled RMS
  double speech_mean_mm = 0;                   // over utterances' pooled RMS of their scored speech frames
  double cell_min_mm = 0, cell_max_mm = 0;     // over every sensor x axis cell
};

// Recorded displacement (position - static) per frame.
std::vector<synth::Pose> recorded_displacement(const Recording& r);

// fitted is scored held out only (in sample is refused); a reference only held out, own_key_poses not with fitted.
std::expected<Evaluation, synth::SynthesisError> evaluate(const std::vector<Recording>& recordings, const synth::Speaker& speaker,
                                                          synth::Model model, const synth::CoarticulationParams& params, Protocol protocol,
                                                          Reference reference = Reference::none,
                                                          SegmentSplit segment_split = SegmentSplit::by_phone);

// Dominance functions of every speech segment of r for one sensor at the recording's frame times (for the
// paper's Fig. 3): one vector per segment of `timeline` (Evaluation::timelines), under the given model.
std::vector<std::vector<double>> dominance_curves(const Recording& r, const synth::Timeline& timeline, const synth::Speaker& speaker,
                                                  synth::Model model, const synth::FittedDominance* fitted,
                                                  const synth::CoarticulationParams& params, int sensor);

}  // namespace fayin::ema
