#pragma once
// From a text to everything that describes its articulation: syllables, a phoneme timeline, the audio when
// espeak-ng timed it, and the synthesized sensor trajectories. The one path the CLI (and later the
// server) takes, so that `fayin synth` and `fayin say` give the same times for the same text.
#include <expected>
#include <optional>
#include <string>
#include <vector>

#include "audio/wav.hpp"
#include "synth/speaker.hpp"
#include "synth/synthesize.hpp"
#include "synth/timeline.hpp"
#include "text/syllable.hpp"

namespace fayin::pipeline {

enum class TimingSource { espeak, table };

struct UtteranceRequest {
  std::string text;
  TimingSource timing = TimingSource::espeak;
  // Speaking-rate factor: 1 = espeak's 175 words per minute. espeak timing takes [kMinEspeakRate,
  // kMaxEspeakRate]; the duration table takes [synth::kMinRate, synth::kMaxRate].
  double rate = 1.0;
  synth::SynthesisOptions synthesis;
};

struct Utterance {
  std::vector<text::Syllable> syllables;
  synth::Timeline timeline;
  TimingSource timing = TimingSource::table;  // what actually timed it
  std::optional<audio::Audio> audio;          // set when espeak timed it
  synth::Trajectories trajectories;
  std::vector<std::string> warnings;  // e.g. espeak could not be aligned: default durations used
};

struct PipelineError {
  bool bad_input = true;  // the request was wrong (exit 2 / HTTP 4xx); else the machine failed (1 / 5xx)
  std::string message;
};

// Limits of one request, checked before any work is done.
inline constexpr std::size_t kMaxTextBytes = 4096;
inline constexpr std::size_t kMaxSyllables = 240;  // about 100 s of speech at the normal rate
// espeak-ng's own range, 80-450 words per minute, as factors of its normal 175.
inline constexpr double kMinEspeakRate = 80.0 / 175.0;
inline constexpr double kMaxEspeakRate = 450.0 / 175.0;
// espeak-ng drops the end of a clause beyond ~130 syllables; long texts are spoken in chunks of this many.
inline constexpr std::size_t kEspeakChunkSyllables = 30;

// The request's text as syllables, with every limit checked: the first step of the functions below.
std::expected<Utterance, PipelineError> parse_utterance(const UtteranceRequest& request);

// Times a parsed utterance (espeak-ng, falling back to the duration table with a warning when espeak
// cannot be aligned) and synthesizes it for the speaker.
std::expected<Utterance, PipelineError> synthesize_utterance(const UtteranceRequest& request, Utterance parsed,
                                                             const synth::Speaker& speaker);
// parse_utterance, then the above.
std::expected<Utterance, PipelineError> synthesize_utterance(const UtteranceRequest& request, const synth::Speaker& speaker);

// Only the front end and espeak-ng: syllables, the aligned timeline and the audio.
std::expected<Utterance, PipelineError> speak_utterance(const UtteranceRequest& request);

std::string_view to_string(TimingSource t);

}  // namespace fayin::pipeline
