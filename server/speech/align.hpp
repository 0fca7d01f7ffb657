#pragma once
// Timing fayin's phoneme segments by espeak-ng's phoneme events, so motion and sound line up.
//
// The events are matched to the syllables' phonemes by a monotone dynamic-programming alignment (an
// edit distance) over the whole utterance. Each espeak phoneme either matches 1 to 3 of ours in one
// syllable as espeak_mnemonics() allows (cost 0), stands in for one phoneme it does not name (cost 1.5),
// or is dropped (0.5 for an inserted glide j w ;, 1 otherwise); a phoneme espeak skipped costs 1.
//
// Times, from the matched events:
//   - an event's interval runs from its time to the next matched event's time, or to the first pause
//     between them ("_:" "_", clause end); the last one runs to the first pause after it, so trailing
//     silence belongs to no segment;
//   - an interval covering several of our phonemes (diphthongs "ai", "Au", "iou", "uei", "ong" ...) is
//     split in fixed proportions: the nucleus weighs kNucleusWeight, every other phoneme 1. The
//     nucleus is the first vowel other than i u v (a in "ai", e in "uei"); failing that the last of
//     i u v (u in "ong" and in "iong"'s "y"). So "ai" is 2/3 a + 1/3 i, "uei" is 1/4 u + 1/2 e + 1/4 i;
//   - a dropped glide gives its time to the segment after it (yi: i starts where espeak's j does,
//     because that j sounds as [i]); any other dropped event extends the segment before it;
//   - a phoneme espeak skipped shares, as above, the interval of a neighbour in its syllable: a vowel
//     joins a following unit that starts with a vowel (qiong, said "tS;h u N": i joins u), any other
//     the unit before it, or the one after when there is none before;
//   - key_s is the midpoint of each segment (the synth module may move key times later).
// Finally every segment is made at least kMinSegmentS long, in order, without overlap, within
// [0, audio_duration_s]; gaps remain only at pauses. Timeline.duration_s is the audio duration.
#include <expected>
#include <string>
#include <vector>

#include "speech/espeak.hpp"
#include "synth/timeline.hpp"
#include "text/syllable.hpp"

namespace fayin::speech {

// Shortest segment produced: about one 50-fps frame, and shorter than any phoneme espeak makes at its
// fastest rate.
inline constexpr double kMinSegmentS = 0.020;
// Share of a diphthong's interval taken by its nucleus, relative to 1 for every other phoneme.
inline constexpr double kNucleusWeight = 2.0;
// The alignment is an error when fewer than this share of the phonemes match an event exactly.
inline constexpr double kMinExactFraction = 0.5;

// How the events were used; exact + substituted + inserted is the number of phonemes.
struct AlignReport {
  int exact = 0;           // phonemes timed by an event the table maps to them
  int substituted = 0;     // phonemes timed by an event that the table maps to something else
  int inserted = 0;        // phonemes espeak gave no event for
  int dropped_glides = 0;  // espeak j/w/; glides that matched no phoneme
  int dropped = 0;         // other espeak phonemes that matched no phoneme
};

// The timeline of the syllables' phonemes (in order, syllable = index into `syllables`), or an error
// naming the text when the events do not fit it: no speech events, a syllable that got no event, fewer
// than kMinExactFraction exact matches, or more phonemes than fit in the audio at kMinSegmentS each.
// Then the caller should fall back to default durations.
std::expected<synth::Timeline, std::string> align_events(const std::vector<text::Syllable>& syllables,
                                                         const std::vector<PhonemeEvent>& events, double audio_duration_s);

// The same, also reporting how the events were used (report is filled on success).
std::expected<synth::Timeline, std::string> align_events(const std::vector<text::Syllable>& syllables,
                                                         const std::vector<PhonemeEvent>& events, double audio_duration_s,
                                                         AlignReport& report);

}  // namespace fayin::speech
