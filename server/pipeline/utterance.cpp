#include "pipeline/utterance.hpp"

#include <fmt/format.h>

#include <cmath>

#include "speech/align.hpp"
#include "speech/espeak.hpp"
#include "synth/default_timing.hpp"
#include "text/front_end.hpp"
#include "text/text_error.hpp"

namespace fayin::pipeline {
namespace {

PipelineError bad_input(std::string message) { return PipelineError{true, std::move(message)}; }

std::expected<void, PipelineError> check_rate(const UtteranceRequest& request) {
  const bool espeak = request.timing == TimingSource::espeak;
  const double low = espeak ? kMinEspeakRate : synth::kMinRate;
  const double high = espeak ? kMaxEspeakRate : synth::kMaxRate;
  if (request.rate >= low && request.rate <= high) return {};
  return std::unexpected(
      bad_input(fmt::format("rate {:g} outside [{:.2f}, {:.2f}] for {} timing", request.rate, low, high, to_string(request.timing))));
}

// espeak starts speaking within ~10 ms and stops at its last phoneme; a clip starts and ends at rest, so
// the audio gets the same silences the duration table uses and the timeline moves with it.
void pad_with_silence(audio::Audio& audio, synth::Timeline& timeline) {
  const synth::TimingOptions silences;
  const auto lead = static_cast<std::size_t>(std::lround(silences.lead_silence_s * audio.sample_rate_hz));
  const auto tail = static_cast<std::size_t>(std::lround(silences.tail_silence_s * audio.sample_rate_hz));
  audio.samples.insert(audio.samples.begin(), lead, 0);
  audio.samples.insert(audio.samples.end(), tail, 0);
  const double shift_s = static_cast<double>(lead) / audio.sample_rate_hz;
  for (synth::TimedPhoneme& p : timeline.phonemes) {
    p.start_s += shift_s;
    p.end_s += shift_s;
    p.key_s += shift_s;
  }
  timeline.duration_s = audio::duration_s(audio);
}

// What espeak-ng's cmn-latn-pinyin voice reads: the tone-numbered pinyin, except that ê must be written
// as ê (its ASCII spelling "eh" is read as English).
std::string espeak_input(const std::vector<text::Syllable>& syllables) {
  std::string out;
  for (const text::Syllable& s : syllables) {
    if (!out.empty()) out += ' ';
    out += s.final_name == "ê" && s.initial.empty() ? "ê" + std::to_string(s.tone) : s.pinyin;
  }
  return out;
}

// Appends one spoken chunk (its audio and aligned timeline) after what is already there.
void append_chunk(audio::Audio& audio, synth::Timeline& timeline, const audio::Audio& chunk_audio, const synth::Timeline& chunk_timeline,
                  int first_syllable) {
  const double offset_s = audio::duration_s(audio);
  if (audio.samples.empty()) audio.sample_rate_hz = chunk_audio.sample_rate_hz;
  audio.samples.insert(audio.samples.end(), chunk_audio.samples.begin(), chunk_audio.samples.end());
  for (synth::TimedPhoneme p : chunk_timeline.phonemes) {
    p.start_s += offset_s;
    p.end_s += offset_s;
    p.key_s += offset_s;
    p.syllable += first_syllable;
    timeline.phonemes.push_back(std::move(p));
  }
}

// espeak's audio and its events aligned to the syllables' phonemes, chunk by chunk. An alignment failure
// is returned as a warning-worthy message in `unaligned` (the caller decides), an espeak failure as an error.
std::expected<void, PipelineError> time_with_espeak(const UtteranceRequest& request, Utterance& u, std::string& unaligned) {
  speech::SpeakOptions options;
  options.rate_wpm = static_cast<int>(std::lround(speech::kDefaultRateWpm * request.rate));
  audio::Audio audio;
  synth::Timeline timeline;
  for (std::size_t first = 0; first < u.syllables.size(); first += kEspeakChunkSyllables) {
    const std::size_t last = std::min(u.syllables.size(), first + kEspeakChunkSyllables);
    const std::vector<text::Syllable> chunk(u.syllables.begin() + static_cast<std::ptrdiff_t>(first),
                                            u.syllables.begin() + static_cast<std::ptrdiff_t>(last));
    auto speech = speech::speak(espeak_input(chunk), options);
    if (!speech) return std::unexpected(PipelineError{false, speech.error()});
    auto aligned = speech::align_events(chunk, speech->events, audio::duration_s(speech->audio));
    if (!aligned) {
      unaligned = aligned.error();
      return {};
    }
    append_chunk(audio, timeline, speech->audio, *aligned, static_cast<int>(first));
  }
  pad_with_silence(audio, timeline);
  u.audio = std::move(audio);
  u.timeline = std::move(timeline);
  u.timing = TimingSource::espeak;
  return {};
}

}  // namespace

std::expected<Utterance, PipelineError> parse_utterance(const UtteranceRequest& request) {
  if (request.text.size() > kMaxTextBytes)
    return std::unexpected(bad_input(fmt::format("text: {} bytes, more than {}", request.text.size(), kMaxTextBytes)));
  if (auto ok = check_rate(request); !ok) return std::unexpected(ok.error());
  auto syllables = text::parse_text(request.text);
  if (!syllables) return std::unexpected(bad_input(text::format_error(syllables.error())));
  if (syllables->empty()) return std::unexpected(bad_input("text: no syllable to synthesize"));
  if (syllables->size() > kMaxSyllables)
    return std::unexpected(bad_input(fmt::format("text: {} syllables, more than {}", syllables->size(), kMaxSyllables)));
  Utterance u;
  u.syllables = std::move(*syllables);
  return u;
}

std::expected<Utterance, PipelineError> speak_utterance(const UtteranceRequest& request) {
  UtteranceRequest espeak_request = request;
  espeak_request.timing = TimingSource::espeak;
  auto u = parse_utterance(espeak_request);
  if (!u) return u;
  std::string unaligned;
  if (auto ok = time_with_espeak(espeak_request, *u, unaligned); !ok) return std::unexpected(ok.error());
  if (!unaligned.empty()) return std::unexpected(PipelineError{false, "espeak-ng's phoneme events do not fit the text: " + unaligned});
  return u;
}

std::expected<Utterance, PipelineError> synthesize_utterance(const UtteranceRequest& request, Utterance parsed,
                                                             const synth::Speaker& speaker) {
  Utterance u = std::move(parsed);
  if (request.timing == TimingSource::espeak) {
    std::string unaligned;
    if (auto ok = time_with_espeak(request, u, unaligned); !ok) return std::unexpected(ok.error());
    if (!unaligned.empty())
      u.warnings.push_back("espeak-ng's phoneme events do not fit the text (" + unaligned + "); default durations used");
  }
  if (u.timing == TimingSource::table) {
    synth::TimingOptions timing;
    timing.rate = request.rate;
    u.timeline = synth::default_timeline(u.syllables, timing);
  }
  synth::place_key_times(u.timeline, speaker);
  auto trajectories = synth::synthesize(u.timeline, speaker, request.synthesis);
  if (!trajectories) return std::unexpected(bad_input(trajectories.error().message));
  u.trajectories = std::move(*trajectories);
  return u;
}

std::expected<Utterance, PipelineError> synthesize_utterance(const UtteranceRequest& request, const synth::Speaker& speaker) {
  auto parsed = parse_utterance(request);
  if (!parsed) return parsed;
  return synthesize_utterance(request, std::move(*parsed), speaker);
}

std::string_view to_string(TimingSource t) { return t == TimingSource::espeak ? "espeak" : "table"; }

}  // namespace fayin::pipeline
