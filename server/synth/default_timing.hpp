#pragma once
// A phoneme timeline without audio: durations from a table of initial classes and tone factors, used when
// espeak-ng is not asked for (or cannot align) and by tests that need a timeline without audio.
//
// Figures (../shared/reference/README.md): isolated syllables last 350–450 ms; aspirated initials are
// longer than unaspirated ones (Mandarin VOT 80–100 ms for p t k); tone 3 is the longest, tone 4 the
// shortest, the neutral tone much shorter. Key times are segment midpoints.
#include <vector>

#include "synth/timeline.hpp"
#include "text/syllable.hpp"

namespace fayin::synth {

// Speaking-rate factors the table accepts; default_timeline clamps to them.
inline constexpr double kMinRate = 0.25;
inline constexpr double kMaxRate = 4.0;

struct TimingOptions {
  double rate = 1.0;            // speaking-rate factor: 2.0 halves every duration; [kMinRate, kMaxRate]
  double lead_silence_s = 0.2;  // rest before the first segment
  double tail_silence_s = 0.2;  // rest after the last segment
};

// Syllable length before the tone factor, s.
inline constexpr double kSyllableBase_s = 0.38;
// Tone factors, indexed by tone 1..5 (index 0 unused).
inline constexpr double kToneFactor[6] = {1.0, 1.0, 1.05, 1.2, 0.85, 0.6};

// The default duration of an initial, s, by manner and aspiration.
double initial_duration_s(std::string_view phoneme_id);

Timeline default_timeline(const std::vector<text::Syllable>& syllables, const TimingOptions& options = {});

}  // namespace fayin::synth
