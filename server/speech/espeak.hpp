#pragma once
// Speech audio and phoneme timing from libespeak-ng, so that animation and sound share one clock.
//
// espeak-ng keeps its state in process globals and is not thread-safe. speak() initializes the library
// once per process (std::call_once) and holds one process-wide mutex for the whole of each synthesis, so
// it may be called from any thread; concurrent calls run one after another. Nothing else in fayin may
// call espeak-ng directly.
//
// Measured with espeak-ng 1.51 (Debian 12), voice cmn-latn-pinyin, 175 wpm: "zhi1 chi1" gives the
// phoneme events ts. 11 ms, i. 125, _| 269, ts.h 281, i. 404, _| 579, _: 579, _ 586 and the clause end
// at 586 ms, 22,050 Hz audio of 586 ms; tones give no events. Repeated calls differ by +-1 ms in event
// times and a few samples in length, because the wave generator carries phase from one call to the next.
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "audio/wav.hpp"

namespace fayin::speech {

// The voice that reads tone-numbered pinyin; the plain "cmn" voice reads some Hanzi as English.
inline constexpr std::string_view kPinyinVoice = "cmn-latn-pinyin";
// Speaking rate in words per minute: espeak's normal rate and the range it accepts
// (espeakRATE_NORMAL, espeakRATE_MINIMUM, espeakRATE_MAXIMUM). At 175 wpm a syllable lasts 230-400 ms.
inline constexpr int kDefaultRateWpm = 175;
inline constexpr int kMinRateWpm = 80;
inline constexpr int kMaxRateWpm = 450;
// Longest text accepted, in bytes. espeak-ng stops speaking a clause after about 130 syllables (measured:
// 133 of 140), so callers speak long texts in chunks (pipeline/utterance.cpp uses 30 syllables).
inline constexpr std::size_t kMaxSpeakTextBytes = 4096;
// Synthesis stops with an error beyond this much audio.
inline constexpr double kMaxSpeechSeconds = 300;

// Name of the event speak() adds where espeak reports the end of a clause (espeakEVENT_END). It is
// longer than the 8 bytes espeak has for a phoneme name, so no espeak phoneme can be mistaken for it.
inline constexpr std::string_view kClauseEndEvent = "(clause end)";

// One espeak event, in the order espeak reported it.
//   name: the phoneme mnemonic (espeak's own, not fayin's id: "ts.", "i.", "Au"), or a marker:
//         "_|" syllable boundary, "_:" and "_" pauses, "(en)"-style language switches, or
//         kClauseEndEvent (see espeak_mnemonics.hpp).
//   start_s: the event's position in the audio, espeak's millisecond count / 1000. espeak may report
//         an event a few ms before the one preceding it, so times are not guaranteed to be sorted.
struct PhonemeEvent {
  std::string name;
  double start_s = 0;
};

struct Speech {
  audio::Audio audio;                // mono 16-bit at espeak's rate (22,050 Hz)
  std::vector<PhonemeEvent> events;  // phoneme events and markers, as reported
};

struct SpeakOptions {
  int rate_wpm = kDefaultRateWpm;  // kMinRateWpm ... kMaxRateWpm
  std::string voice = std::string(kPinyinVoice);
  // The directory that contains espeak-ng-data (or that directory itself); unset for the library's
  // default. espeak reads it once, at the first call in the process: a later call naming a different
  // path is an error, a later unset one uses whatever was loaded. A path that is not a directory is an
  // error (espeak itself would silently fall back to its default).
  std::optional<std::string> data_path;
};

// Synthesizes tone-numbered pinyin ("zhi1 chi1", "ni3 hao3 ma5") and records espeak's phoneme events.
// Errors: empty or oversized text, a rate outside the range, a missing voice (named), espeak failing
// to initialize or to synthesize, or audio longer than kMaxSpeechSeconds.
std::expected<Speech, std::string> speak(std::string_view tone_numbered_pinyin, const SpeakOptions& options = {});

}  // namespace fayin::speech
