#pragma once
// Hand-built syllables for the speech tests (the text front end is tested on its own), and a check of
// the timeline invariants every alignment must keep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "speech/align.hpp"
#include "synth/timeline.hpp"
#include "text/syllable.hpp"

namespace fayin::speech::testing {

// A syllable as the front end would deliver it; the tone is the pinyin's trailing digit.
inline text::Syllable make_syllable(std::string pinyin, std::string initial, std::string final_name, std::vector<std::string> phonemes) {
  text::Syllable s;
  s.source = pinyin;
  s.tone = pinyin.back() - '0';
  s.pinyin = std::move(pinyin);
  s.initial = std::move(initial);
  s.final_name = std::move(final_name);
  s.phonemes = std::move(phonemes);
  return s;
}

// Syllables by pinyin, covering every initial and every final of mandarin_finals.tsv (except the
// interjection ê), with and without an initial.
inline const std::vector<text::Syllable>& corpus() {
  static const std::vector<text::Syllable> all = {
      // the paper's Table 1 texts
      make_syllable("ge1", "g", "e", {"g", "e"}),
      make_syllable("ne1", "n", "e", {"n", "e"}),
      make_syllable("le1", "l", "e", {"l", "e"}),
      make_syllable("ri1", "r", "-i[ʅ]", {"r", "iii"}),
      make_syllable("de1", "d", "e", {"d", "e"}),
      make_syllable("qi1", "q", "i", {"q", "i"}),
      make_syllable("zi1", "z", "-i[ɿ]", {"z", "ii"}),
      make_syllable("zhi1", "zh", "-i[ʅ]", {"zh", "iii"}),
      make_syllable("he1", "h", "e", {"h", "e"}),
      make_syllable("xi1", "x", "i", {"x", "i"}),
      make_syllable("ci1", "c", "-i[ɿ]", {"c", "ii"}),
      make_syllable("chi1", "ch", "-i[ʅ]", {"ch", "iii"}),
      make_syllable("si1", "s", "-i[ɿ]", {"s", "ii"}),
      make_syllable("shi1", "sh", "-i[ʅ]", {"sh", "iii"}),
      // every final after an initial
      make_syllable("ba1", "b", "a", {"b", "a"}),
      make_syllable("pa4", "p", "a", {"p", "a"}),
      make_syllable("ma5", "m", "a", {"m", "a"}),
      make_syllable("fa3", "f", "a", {"f", "a"}),
      make_syllable("ta1", "t", "a", {"t", "a"}),
      make_syllable("ka3", "k", "a", {"k", "a"}),
      make_syllable("bo1", "b", "o", {"b", "o"}),
      make_syllable("bi1", "b", "i", {"b", "i"}),
      make_syllable("bu4", "b", "u", {"b", "u"}),
      make_syllable("lv4", "l", "ü", {"l", "v"}),
      make_syllable("nv3", "n", "ü", {"n", "v"}),
      make_syllable("ni3", "n", "i", {"n", "i"}),
      make_syllable("bai2", "b", "ai", {"b", "a", "i"}),
      make_syllable("bei1", "b", "ei", {"b", "e", "i"}),
      make_syllable("hao3", "h", "ao", {"h", "A", "u"}),
      make_syllable("dou1", "d", "ou", {"d", "o", "u"}),
      make_syllable("jia1", "j", "ia", {"j", "i", "a"}),
      make_syllable("jie1", "j", "ie", {"j", "i", "E"}),
      make_syllable("gua1", "g", "ua", {"g", "u", "a"}),
      make_syllable("guo2", "g", "uo", {"g", "u", "o"}),
      make_syllable("xue2", "x", "üe", {"x", "v", "E"}),
      make_syllable("xiao4", "x", "iao", {"x", "i", "A", "u"}),
      make_syllable("jiao1", "j", "iao", {"j", "i", "A", "u"}),
      make_syllable("liu2", "l", "iou", {"l", "i", "o", "u"}),
      make_syllable("guai1", "g", "uai", {"g", "u", "a", "i"}),
      make_syllable("gui4", "g", "uei", {"g", "u", "e", "i"}),
      make_syllable("ban1", "b", "an", {"b", "a", "n"}),
      make_syllable("jian1", "j", "ian", {"j", "i", "E", "n"}),
      make_syllable("guan1", "g", "uan", {"g", "u", "a", "n"}),
      make_syllable("duan1", "d", "uan", {"d", "u", "a", "n"}),
      make_syllable("juan1", "j", "üan", {"j", "v", "E", "n"}),
      make_syllable("ben1", "b", "en", {"b", "@", "n"}),
      make_syllable("jin1", "j", "in", {"j", "i", "n"}),
      make_syllable("dun4", "d", "uen", {"d", "u", "@", "n"}),
      make_syllable("jun1", "j", "ün", {"j", "v", "n"}),
      make_syllable("bang1", "b", "ang", {"b", "A", "ng"}),
      make_syllable("jiang1", "j", "iang", {"j", "i", "A", "ng"}),
      make_syllable("zhuang1", "zh", "uang", {"zh", "u", "A", "ng"}),
      make_syllable("beng1", "b", "eng", {"b", "e", "ng"}),
      make_syllable("jing1", "j", "ing", {"j", "i", "ng"}),
      make_syllable("dong1", "d", "ong", {"d", "u", "ng"}),
      make_syllable("jiong3", "j", "iong", {"j", "i", "u", "ng"}),
      // zero initial
      make_syllable("a1", "", "a", {"a"}),
      make_syllable("o1", "", "o", {"o"}),
      make_syllable("e2", "", "e", {"e"}),
      make_syllable("er4", "", "er", {"er"}),
      make_syllable("ai4", "", "ai", {"a", "i"}),
      make_syllable("ao4", "", "ao", {"A", "u"}),
      make_syllable("ou1", "", "ou", {"o", "u"}),
      make_syllable("an1", "", "an", {"a", "n"}),
      make_syllable("en1", "", "en", {"@", "n"}),
      make_syllable("ang1", "", "ang", {"A", "ng"}),
      make_syllable("eng1", "", "eng", {"e", "ng"}),
      make_syllable("yi1", "", "i", {"i"}),
      make_syllable("wu3", "", "u", {"u"}),
      make_syllable("yu2", "", "ü", {"v"}),
      make_syllable("ya1", "", "ia", {"i", "a"}),
      make_syllable("ye1", "", "ie", {"i", "E"}),
      make_syllable("yao1", "", "iao", {"i", "A", "u"}),
      make_syllable("you3", "", "iou", {"i", "o", "u"}),
      make_syllable("wa1", "", "ua", {"u", "a"}),
      make_syllable("wo3", "", "uo", {"u", "o"}),
      make_syllable("wai4", "", "uai", {"u", "a", "i"}),
      make_syllable("wei4", "", "uei", {"u", "e", "i"}),
      make_syllable("yan4", "", "ian", {"i", "E", "n"}),
      make_syllable("yin1", "", "in", {"i", "n"}),
      make_syllable("ying1", "", "ing", {"i", "ng"}),
      make_syllable("wan3", "", "uan", {"u", "a", "n"}),
      make_syllable("wen2", "", "uen", {"u", "@", "n"}),
      make_syllable("weng1", "", "ueng", {"u", "e", "ng"}),
      make_syllable("yuan2", "", "üan", {"v", "E", "n"}),
      make_syllable("yun2", "", "ün", {"v", "n"}),
      make_syllable("yue4", "", "üe", {"v", "E"}),
      make_syllable("yang2", "", "iang", {"i", "A", "ng"}),
      make_syllable("wang2", "", "uang", {"u", "A", "ng"}),
      make_syllable("yong3", "", "iong", {"i", "u", "ng"}),
      // espeak quirks: qiong omits the i, shun says "o-" for @
      make_syllable("qiong2", "q", "iong", {"q", "i", "u", "ng"}),
      make_syllable("shun4", "sh", "uen", {"sh", "u", "@", "n"}),
  };
  return all;
}

// The corpus syllables for a space-separated pinyin text; fails the test on an unknown syllable.
inline std::vector<text::Syllable> syllables(const std::string& text) {
  std::vector<text::Syllable> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t space = std::min(text.find(' ', at), text.size());
    const std::string token = text.substr(at, space - at);
    at = space + 1;
    bool found = false;
    for (const text::Syllable& s : corpus()) {
      if (s.pinyin != token) continue;
      out.push_back(s);
      found = true;
      break;
    }
    EXPECT_TRUE(found) << "no corpus syllable " << token;
  }
  return out;
}

inline std::string pinyin_text(const std::vector<text::Syllable>& syllables) {
  std::string out;
  for (const text::Syllable& s : syllables) out += (out.empty() ? "" : " ") + s.pinyin;
  return out;
}

// Every segment in order, at least kMinSegmentS long (within rounding), not overlapping, within
// [0, duration_s], key inside the segment, and the phonemes exactly those of the syllables.
inline ::testing::AssertionResult is_valid_timeline(const synth::Timeline& t, const std::vector<text::Syllable>& syllables,
                                                    double duration_s) {
  constexpr double kRounding = 1e-9;
  if (std::abs(t.duration_s - duration_s) > kRounding)
    return ::testing::AssertionFailure() << "duration " << t.duration_s << " != " << duration_s;
  std::size_t k = 0;
  for (std::size_t s = 0; s < syllables.size(); ++s) {
    for (const std::string& id : syllables[s].phonemes) {
      if (k >= t.phonemes.size()) return ::testing::AssertionFailure() << "missing phoneme " << id;
      const synth::TimedPhoneme& p = t.phonemes[k];
      if (p.phoneme != id || p.syllable != static_cast<int>(s))
        return ::testing::AssertionFailure() << "segment " << k << " is " << p.phoneme << "/" << p.syllable << ", expected " << id << "/"
                                             << s;
      if (p.start_s < -kRounding || p.end_s > duration_s + kRounding)
        return ::testing::AssertionFailure() << "segment " << k << " outside [0, duration]";
      if (p.end_s - p.start_s < kMinSegmentS - kRounding)
        return ::testing::AssertionFailure() << "segment " << k << " (" << id << ") lasts " << p.end_s - p.start_s << " s";
      if (p.key_s < p.start_s || p.key_s > p.end_s) return ::testing::AssertionFailure() << "segment " << k << " key outside the segment";
      if (k > 0 && p.start_s < t.phonemes[k - 1].end_s - kRounding)
        return ::testing::AssertionFailure() << "segment " << k << " overlaps the one before";
      ++k;
    }
  }
  if (k != t.phonemes.size()) return ::testing::AssertionFailure() << "extra segments";
  return ::testing::AssertionSuccess();
}

}  // namespace fayin::speech::testing
