#pragma once
// A phoneme timeline: when each segment of an utterance starts, peaks and ends. It comes from espeak-ng's
// phoneme events (so motion and sound line up), from a recording's label file, or from the default
// duration table. Times are seconds from the start of the clip; silence is the time before the first
// segment and after the last one, up to duration_s.
#include <string>
#include <vector>

namespace fayin::synth {

struct TimedPhoneme {
  std::string phoneme;  // phoneme id, as in text::phoneme_inventory()
  double start_s = 0;
  double end_s = 0;
  double key_s = 0;  // the key (target) time t_pk, start_s <= key_s <= end_s
  int syllable = 0;  // index of the syllable the segment belongs to
};

struct Timeline {
  std::vector<TimedPhoneme> phonemes;  // in time order, non-overlapping
  double duration_s = 0;               // clip length, >= the last segment's end
};

}  // namespace fayin::synth
