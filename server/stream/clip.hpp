#pragma once
// A clip: one text synthesized for one speaker (audio, phoneme timeline, sensor trajectories), or one of the
// speaker's imported EMA recordings replayed (its recorded movement, no audio), its frames deformed on the
// speaker's head and encoded once as wire messages (wire.hpp) that every viewer shares.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/utterance.hpp"
#include "stream/head_model.hpp"
#include "synth/speaker.hpp"
#include "synth/synthesize.hpp"
#include "synth/timeline.hpp"
#include "text/syllable.hpp"

namespace fayin::stream {

// Everything that determines a clip (with the speaker's targets, or the recording's data, which the key hashes).
// Exactly one of text and recording is set; a recording clip uses only speaker and fps of the rest.
struct ClipRequest {
  std::string text;
  std::string recording;  // the name of one of the speaker's imported recordings ("fsew0_001")
  std::string speaker = "default";
  synth::Model model = synth::Model::cm;
  double rate = 1.0;  // speaking-rate factor (pipeline::UtteranceRequest::rate)
  double fps = 60.0;  // frames per second of the clip, [kMinClipFps, kMaxClipFps]
  pipeline::TimingSource timing = pipeline::TimingSource::espeak;
};

// Frames per second of a clip. At least 1, so that a frame interval (at the slowest playback speed, 20 s) stays
// a sane duration.
inline constexpr double kMinClipFps = 1.0;
inline constexpr double kMaxClipFps = 120.0;
// A keyframe every this much clip time: a viewer that lost a frame waits at most this long (divided by its
// playback speed) for the next one; deltas between keyframes are a fraction of a keyframe's size.
inline constexpr double kKeyframeInterval_s = 0.5;

// How many of a clip's frames are made, for a clip shared before its last frame is (ClipMaker::start): frames are
// made in order, and each is written before the count passes it (release), so a reader that loads the count
// (acquire) may read every frame below it.
struct FrameProgress {
  // The count, and kFailed once making the rest threw (the count then stops where it is): one atomic, so that a
  // waiter is woken by either.
  static constexpr std::size_t kFailed = std::size_t{1} << 63;
  std::atomic<std::size_t> state{0};

  std::size_t made() const { return state.load(std::memory_order_acquire) & ~kFailed; }
  bool failed() const { return (state.load(std::memory_order_acquire) & kFailed) != 0; }
  void publish(std::size_t frames_made);
  void fail();
};

struct Clip {
  std::string id;              // 16 hex digits of the key's hash
  std::uint64_t key_hash = 0;  // the same, as the frames' clip key
  std::string key;             // the canonical description it was made from
  ClipRequest request;
  std::string text;  // what is said: the request's text, or the recording's word labels ("" without)
  synth::Provenance speaker_provenance = synth::Provenance::estimate;
  std::string speaker_note;  // report::provenance_note
  std::shared_ptr<const HeadModel> head;
  std::vector<text::Syllable> syllables;
  synth::Timeline timeline;
  pipeline::TimingSource timing = pipeline::TimingSource::espeak;  // what actually timed it
  std::vector<std::string> warnings;
  std::size_t frame_count = 0;
  std::size_t keyframe_interval = 1;                       // frames; frame i is a keyframe when i % keyframe_interval == 0
  std::vector<std::shared_ptr<const std::string>> frames;  // wire messages, one per frame (null until made)
  std::vector<std::uint64_t> palate_contacts;              // per frame, the EPG electrodes touched (deform/palate_contact.hpp)
  // Null when every frame was made before the clip was shared; else frames[i] and palate_contacts[i] may be read
  // only once frames_made() > i.
  std::shared_ptr<FrameProgress> progress;
  std::string wav;                // the audio when espeak timed it, else empty (always for a recording)
  std::string trajectories_json;  // report::write_json
  double make_ms = 0.0;           // until the clip could be shared: synthesis and its first frames (ClipMaker::start), measured

  bool is_keyframe(std::size_t frame) const { return frame % keyframe_interval == 0; }
  // The keyframe at or before a frame.
  std::size_t keyframe_before(std::size_t frame) const { return frame - frame % keyframe_interval; }
  std::uint32_t time_us(std::size_t frame) const;
  std::size_t frames_made() const;
  bool complete() const { return frames_made() == frame_count; }
  // Blocks until every frame is made; false when making them failed (then they never will be).
  bool wait_complete() const;
  // Memory held, for the cache's bound; of a clip still being made, with its frames not yet made counted at the
  // mean size of those made.
  std::size_t bytes() const;
};

}  // namespace fayin::stream
