#include "deform/phoneme_rule.hpp"

namespace fayin::deform {

double blend_phoneme_rule(const synth::Timeline& timeline, double t_s, PhonemeTarget target, double silence_target,
                          const synth::CoarticulationParams& params) {
  double weighted = 0;
  double total = 0;
  auto add = [&](double value, double start_s, double key_s, double end_s) {
    const double d = synth::dominance_at(synth::make_dominance(1.0, start_s, key_s, end_s, params), t_s);  // eqs. 2–3
    weighted += value * d;
    total += d;
  };
  const auto& segments = timeline.phonemes;
  const double first = segments.empty() ? timeline.duration_s : segments.front().start_s;
  const double last = segments.empty() ? timeline.duration_s : segments.back().end_s;
  if (first > 0) add(silence_target, 0.0, 0.5 * first, first);
  for (const synth::TimedPhoneme& p : segments) add(target(p.phoneme), p.start_s, p.key_s, p.end_s);
  if (timeline.duration_s > last) add(silence_target, last, 0.5 * (last + timeline.duration_s), timeline.duration_s);
  if (!(total > 0)) return 0.0;
  return weighted / total;
}

}  // namespace fayin::deform
