#include "pipeline/utterance.hpp"

#include <cmath>

#include "speech/align.hpp"
#include "speech/espeak.hpp"
#include "synth/default_timing.hpp"
#include "text/front_end.hpp"
#include "text/text_error.hpp"

namespace fayin::pipeline {
namespace {

std::expected<Utterance, PipelineError> parse(const UtteranceRequest& request) {
  if (request.text.size() > kMaxTextBytes)
    return std::unexpected(PipelineError{true, "text: longer than " + std::to_string(kMaxTextBytes) + " bytes"});
  if (!(request.rate >= kMinRate && request.rate <= kMaxRate))
    return std::unexpected(PipelineError{true, "rate " + std::to_string(request.rate) + " outside [0.25, 4]"});
  auto syllables = text::parse_text(request.text);
  if (!syllables) return std::unexpected(PipelineError{true, text::format_error(syllables.error())});
  if (syllables->empty()) return std::unexpected(PipelineError{true, "text: no syllable to synthesize"});
  Utterance u;
  u.syllables = std::move(*syllables);
  return u;
}

// espeak starts speaking within ~10 ms and stops at its last phoneme; a clip starts and ends at rest, so
// the audio gets the same silences the duration table uses and the timeline moves with it.
void pad_with_silence(speech::Audio& audio, synth::Timeline& timeline) {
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
  timeline.duration_s = speech::duration_s(audio);
}

// espeak's audio and its events aligned to the syllables' phonemes.
std::expected<void, PipelineError> time_with_espeak(const UtteranceRequest& request, Utterance& u) {
  speech::SpeakOptions options;
  options.rate_wpm = static_cast<int>(std::lround(speech::kDefaultRateWpm * request.rate));
  if (options.rate_wpm < speech::kMinRateWpm || options.rate_wpm > speech::kMaxRateWpm)
    return std::unexpected(PipelineError{true, "rate " + std::to_string(request.rate) + " is outside what espeak-ng speaks (" +
                                                   std::to_string(speech::kMinRateWpm) + "-" +
                                                   std::to_string(speech::kMaxRateWpm) + " words per minute)"});
  auto speech = speech::speak(text::to_tone_numbered(u.syllables), options);
  if (!speech) return std::unexpected(PipelineError{false, speech.error()});
  auto timeline = speech::align_events(u.syllables, speech->events, speech::duration_s(speech->audio));
  u.audio = std::move(speech->audio);
  if (!timeline) {
    u.warnings.push_back("espeak-ng events could not be aligned (" + timeline.error() + "); default durations used");
    return {};
  }
  u.timeline = std::move(*timeline);
  pad_with_silence(*u.audio, u.timeline);
  u.timing = TimingSource::espeak;
  return {};
}

}  // namespace

std::expected<Utterance, PipelineError> speak_utterance(const UtteranceRequest& request) {
  auto u = parse(request);
  if (!u) return u;
  if (auto ok = time_with_espeak(request, *u); !ok) return std::unexpected(ok.error());
  if (u->timing != TimingSource::espeak)
    return std::unexpected(PipelineError{false, u->warnings.back()});
  return u;
}

std::expected<Utterance, PipelineError> synthesize_utterance(const UtteranceRequest& request,
                                                             const synth::Speaker& speaker) {
  auto u = parse(request);
  if (!u) return u;
  if (request.timing == TimingSource::espeak) {
    if (auto ok = time_with_espeak(request, *u); !ok) return std::unexpected(ok.error());
  }
  if (u->timing == TimingSource::table) {
    synth::TimingOptions timing;
    timing.rate = request.rate;
    u->timeline = synth::default_timeline(u->syllables, timing);
  }
  auto trajectories = synth::synthesize(u->timeline, speaker, request.synthesis);
  if (!trajectories) return std::unexpected(PipelineError{true, trajectories.error().message});
  u->trajectories = std::move(*trajectories);
  return u;
}

std::string_view to_string(TimingSource t) { return t == TimingSource::espeak ? "espeak" : "table"; }

}  // namespace fayin::pipeline
