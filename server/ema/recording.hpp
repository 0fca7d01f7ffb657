#pragma once
// One imported utterance in the head frame: articulatory positions per frame (mm; x anterior, y left,
// z up), which sensors were recorded, the labels, the static (rest) frame and each phone's key frame
// (paper §3.1).
#include <array>
#include <expected>
#include <string>
#include <vector>

#include "ema/ema_error.hpp"
#include "ema/labels.hpp"
#include "ema/manifest.hpp"
#include "ema/raw_recording.hpp"
#include "synth/speaker.hpp"

namespace fayin::ema {

using SensorMask = std::array<bool, synth::kSensorCount>;

struct Recording {
  std::string name;    // utterance id: the file's stem ("fsew0_001")
  std::string source;  // file names as given
  double sample_rate_hz = 0;
  double t0_s = 0;                       // time of frame 0 on the labels' clock
  std::vector<synth::Pose> position_mm;  // #frames; rows of absent sensors are 0
  SensorMask present{};
  std::vector<Segment> phones;  // every label of the file; speech segments carry key_s
  std::vector<Segment> words;
  std::array<double, 2> static_interval_s{};
  synth::Pose static_mm = synth::Pose::Zero();

  std::size_t frame_count() const { return position_mm.size(); }
  double time_s(std::size_t frame) const { return t0_s + static_cast<double>(frame) / sample_rate_hz; }
};

// Reads path (and its label file), maps channels through the manifest, converts to mm and fayin's axes,
// corrects head motion unless the manifest says the data are corrected, then finds the static frame and
// the key frames. Errors name the file and what is wrong.
std::expected<Recording, EmaError> load_recording(const Manifest& manifest, const std::string& path);

// Maps a reader's channels through the manifest (no labels, no head correction); exposed for tests and
// the benchmark. references receives the three reference tracks when the manifest maps them.
struct MappedFrames {
  std::vector<synth::Pose> articulatory;
  std::vector<Eigen::Matrix<double, synth::kReferenceCount, 3, Eigen::RowMajor>> references;
  SensorMask present{};
  std::vector<double> time_s;
};
std::expected<MappedFrames, EmaError> map_channels(const Manifest& manifest, const RawRecording& raw, std::string_view name);

// Reads a file of the manifest's format.
std::expected<RawRecording, EmaError> read_raw(const Manifest& manifest, const std::string& path);

// The static interval: the manifest's, else the longest silence (labelled or an unlabelled gap) before the
// first speech segment. Fails when there is none.
std::expected<std::array<double, 2>, EmaError> find_static_interval(const Manifest& manifest, const std::vector<Segment>& phones,
                                                                    double first_frame_s, std::string_view name);

// The per-coordinate median over frames [begin, end).
synth::Pose median_pose(const std::vector<synth::Pose>& frames, std::size_t begin, std::size_t end);

// The frame in [begin, end) farthest (Euclidean, over the present sensors) from static_mm.
std::size_t key_frame(const std::vector<synth::Pose>& frames, const SensorMask& present, const synth::Pose& static_mm, std::size_t begin,
                      std::size_t end);

// The first frame at or after t_s (clamped to [0, frame_count]).
std::size_t frame_at(const Recording& r, double t_s);

// A token of a phone: the displacement at its key time, key - static (R_p's summand), with the sensors the
// recording lacks set to 0.
synth::Pose key_displacement(const Recording& r, double key_s);

// Sets t's R_p, spread and token count from a phone's tokens: their mean and population standard deviation per axis.
void average_tokens(const std::vector<synth::Pose>& tokens, synth::PhonemeTarget& t);

// The median of key fractions (key - start) / (end - start) (which it reorders); 0.5, the midpoint, for none.
double median_key_fraction(std::vector<double> fractions);

// A speaker from recordings: rest = mean static frame; R_p = mean over tokens of key - static; spread = the
// tokens' population standard deviation per axis; key fraction = the tokens' median (key - start) / (end -
// start); sensors absent from every recording get 0. Every target gets dominance 1 on every sensor (the cm
// model's neutral choice for measured targets).
synth::Speaker build_speaker(const std::string& id, const std::string& name, const std::vector<Recording>& recordings,
                             const Manifest& manifest, const std::string& sources);

}  // namespace fayin::ema
