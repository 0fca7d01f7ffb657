#include "synth/default_timing.hpp"

#include <algorithm>

#include "text/phoneme.hpp"

namespace fayin::synth {
namespace {

// Relative weights of a final's segments: a medial glide (i u ü before a vowel) and an off-glide or nasal
// coda are shorter than the nucleus.
constexpr double kGlideWeight = 0.6;
constexpr double kNucleusWeight = 1.0;
constexpr double kCodaWeight = 0.7;
// The final keeps at least this share of its syllable however long the initial is.
constexpr double kMinFinalShare = 0.45;

// Weight of each segment of a final (the phonemes after the initial).
std::vector<double> final_weights(const std::vector<std::string>& final_phonemes) {
  const std::size_t n = final_phonemes.size();
  std::vector<double> w(n, kNucleusWeight);
  if (n < 2) return w;
  const bool glide_first = text::is_high_vowel(final_phonemes[0]) && text::is_vowel(final_phonemes[1]);
  if (glide_first) w[0] = kGlideWeight;
  if (!glide_first || n == 3) w[n - 1] = kCodaWeight;  // ai ao an ang ... and the third of iao uai ian ...
  return w;
}

}  // namespace

double initial_duration_s(std::string_view phoneme_id) {
  const text::Phoneme* p = text::find_phoneme(phoneme_id);
  if (p == nullptr) return 0.08;
  switch (p->manner) {
    case text::Manner::stop: return p->aspirated ? 0.11 : 0.05;
    case text::Manner::affricate: return p->aspirated ? 0.15 : 0.09;
    case text::Manner::fricative: return 0.14;
    case text::Manner::nasal: return 0.08;
    case text::Manner::lateral: return 0.07;
    case text::Manner::approximant: return 0.09;
    case text::Manner::vowel: return 0.08;
  }
  return 0.08;
}

Timeline default_timeline(const std::vector<text::Syllable>& syllables, const TimingOptions& options) {
  const double scale = 1.0 / std::clamp(options.rate, kMinRate, kMaxRate);
  Timeline timeline;
  double t = options.lead_silence_s * scale;
  for (std::size_t si = 0; si < syllables.size(); ++si) {
    const text::Syllable& syl = syllables[si];
    const int tone = std::clamp(syl.tone, 1, 5);
    const double syllable_s = kSyllableBase_s * kToneFactor[tone] * scale;
    double final_s = syllable_s;
    std::size_t first_final = 0;
    if (!syl.initial.empty() && !syl.phonemes.empty()) {
      const double initial_s = std::min(initial_duration_s(syl.phonemes[0]) * scale, syllable_s * (1 - kMinFinalShare));
      timeline.phonemes.push_back({syl.phonemes[0], t, t + initial_s, t + 0.5 * initial_s, static_cast<int>(si)});
      t += initial_s;
      final_s -= initial_s;
      first_final = 1;
    }
    const std::vector<std::string> fin(syl.phonemes.begin() + static_cast<std::ptrdiff_t>(first_final), syl.phonemes.end());
    const std::vector<double> weights = final_weights(fin);
    double total = 0;
    for (double w : weights) total += w;
    for (std::size_t k = 0; k < fin.size(); ++k) {
      const double d = final_s * weights[k] / total;
      timeline.phonemes.push_back({fin[k], t, t + d, t + 0.5 * d, static_cast<int>(si)});
      t += d;
    }
  }
  timeline.duration_s = t + options.tail_silence_s * scale;
  return timeline;
}

}  // namespace fayin::synth
