#include "speech/align.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "speech/espeak.hpp"
#include "speech/espeak_mnemonics.hpp"
#include "speech/testing_corpus.hpp"

namespace fayin::speech {
namespace {

using ::testing::HasSubstr;
using testing::is_valid_timeline;
using testing::syllables;

constexpr double kExact = 1e-9;
// espeak's event times jitter by 1 ms between calls (see espeak_test.cpp)
constexpr double kEventToleranceS = 0.015;

struct Ms {
  const char* name;
  int ms;
};

std::vector<PhonemeEvent> events_ms(std::initializer_list<Ms> list) {
  std::vector<PhonemeEvent> out;
  for (const Ms& e : list) out.push_back({e.name, e.ms / 1000.0});
  return out;
}

const std::string kEnd(kClauseEndEvent);

std::vector<PhonemeEvent> sounds(const std::vector<PhonemeEvent>& events) {
  std::vector<PhonemeEvent> out;
  for (const PhonemeEvent& e : events) {
    if (!is_espeak_marker(e.name)) out.push_back(e);
  }
  return out;
}

Speech must_speak(const std::vector<text::Syllable>& s) {
  auto r = speak(testing::pinyin_text(s));
  EXPECT_TRUE(r) << r.error();
  return r ? std::move(*r) : Speech{};
}

// espeak's events for the syllables, aligned; checks the invariants and returns the timeline.
synth::Timeline align_spoken(const std::vector<text::Syllable>& s, AlignReport& report, Speech* speech = nullptr) {
  Speech spoken = must_speak(s);
  auto t = align_events(s, spoken.events, duration_s(spoken.audio), report);
  EXPECT_TRUE(t) << t.error();
  if (!t) return {};
  EXPECT_TRUE(is_valid_timeline(*t, s, duration_s(spoken.audio))) << testing::pinyin_text(s);
  if (speech != nullptr) *speech = std::move(spoken);
  return *t;
}

// the measured espeak-ng 1.51 events of "zhi1 chi1"
const std::vector<PhonemeEvent> kZhiChi = events_ms(
    {{"ts.", 11}, {"i.", 125}, {"_|", 269}, {"ts.h", 281}, {"i.", 404}, {"_|", 579}, {"_:", 579}, {"_", 586}, {kEnd.c_str(), 586}});

TEST(Align, ZhiChiStartsAtEventsAndEndsWhereSpeechEnds) {
  const auto t = align_events(syllables("zhi1 chi1"), kZhiChi, 0.586);
  ASSERT_TRUE(t) << t.error();
  ASSERT_TRUE(is_valid_timeline(*t, syllables("zhi1 chi1"), 0.586));
  const double start[] = {0.011, 0.125, 0.281, 0.404};
  // end = next start; the last ends at the pause at 579 ms, not at the end of the trailing silence
  const double end[] = {0.125, 0.281, 0.404, 0.579};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(t->phonemes[k].start_s, start[k], kExact) << k;
    EXPECT_NEAR(t->phonemes[k].end_s, end[k], kExact) << k;
    EXPECT_NEAR(t->phonemes[k].key_s, (start[k] + end[k]) / 2, kExact) << k;
  }
  EXPECT_DOUBLE_EQ(t->duration_s, 0.586);
}

TEST(Align, ZhiChiFromEspeakStartsNearTheMeasuredEvents) {
  AlignReport report;
  const synth::Timeline t = align_spoken(syllables("zhi1 chi1"), report);
  ASSERT_EQ(t.phonemes.size(), 4U);
  const char* ids[] = {"zh", "iii", "ch", "iii"};
  const double start[] = {0.011, 0.125, 0.281, 0.404};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(t.phonemes[k].phoneme, ids[k]);
    EXPECT_NEAR(t.phonemes[k].start_s, start[k], kEventToleranceS) << k;
  }
  EXPECT_EQ(report.exact, 4);
}

TEST(Align, SplitsADiphthongByNucleusWeight) {
  // gui4: k 38 ms, uei 64, speech ends 203: uei's 139 ms go 1/4 u, 1/2 e (nucleus), 1/4 i
  const auto t = align_events(syllables("gui4"), events_ms({{"k", 38}, {"uei", 64}, {"_|", 203}, {"_:", 203}, {"_", 210}}), 0.210);
  ASSERT_TRUE(t) << t.error();
  ASSERT_TRUE(is_valid_timeline(*t, syllables("gui4"), 0.210));
  const double uei = 0.203 - 0.064;
  EXPECT_NEAR(t->phonemes[1].end_s - t->phonemes[1].start_s, uei / 4, kExact);
  EXPECT_NEAR(t->phonemes[2].end_s - t->phonemes[2].start_s, uei / 2, kExact);
  EXPECT_NEAR(t->phonemes[3].end_s - t->phonemes[3].start_s, uei / 4, kExact);

  // ong = u ng: the vowel is the nucleus, 2/3 of the interval
  const auto d = align_events(syllables("dong1"), events_ms({{"t", 38}, {"ong", 59}, {"_:", 285}}), 0.292);
  ASSERT_TRUE(d) << d.error();
  EXPECT_NEAR(d->phonemes[1].end_s - d->phonemes[1].start_s, (0.285 - 0.059) * 2 / 3, kExact);

  // jiong's "y" covers i u: with no lower vowel the last high vowel (u) is the nucleus
  const auto j = align_events(syllables("jiong3"), events_ms({{"tS;", 38}, {"y", 118}, {"N", 272}, {"_:", 365}}), 0.372);
  ASSERT_TRUE(j) << j.error();
  EXPECT_NEAR(j->phonemes[1].end_s - j->phonemes[1].start_s, (0.272 - 0.118) / 3, kExact);
  EXPECT_NEAR(j->phonemes[2].end_s - j->phonemes[2].start_s, (0.272 - 0.118) * 2 / 3, kExact);
}

TEST(Align, DiphthongSyllablesGiveEveryPhonemeASegment) {
  for (const char* text :
       {"hao3", "xue2", "gui4", "ni3 hao3 ma5", "xue2 xiao4", "zhuang1 jiong3", "gui4 liu2 dun4", "lv4 nv3", "guai1 yuan2 wei4"}) {
    AlignReport report;
    const auto s = syllables(text);
    align_spoken(s, report);
    std::size_t n = 0;
    for (const auto& syl : s) n += syl.phonemes.size();
    EXPECT_EQ(report.exact, static_cast<int>(n)) << text;
  }
}

TEST(Align, Table1TextsAlignEveryPhonemeAtItsEvent) {
  const auto s = syllables("ge1 ne1 le1 ri1 de1 qi1 zi1 zhi1 he1 xi1 ci1 chi1 si1 shi1");
  AlignReport report;
  Speech spoken;
  const synth::Timeline t = align_spoken(s, report, &spoken);
  ASSERT_EQ(t.phonemes.size(), 28U);
  EXPECT_EQ(report.exact, 28);
  // each of these syllables is two espeak phonemes, one per fayin phoneme
  const std::vector<PhonemeEvent> v = sounds(spoken.events);
  ASSERT_EQ(v.size(), 28U);
  for (std::size_t k = 0; k < 28; ++k) EXPECT_NEAR(t.phonemes[k].start_s, v[k].start_s, kExact) << k;
}

TEST(Align, EveryCorpusSyllableAlignsExactly) {
  for (const text::Syllable& syllable : testing::corpus()) {
    if (syllable.pinyin == "qiong2" || syllable.pinyin == "shun4") continue;  // espeak quirks, below
    AlignReport report;
    align_spoken({syllable}, report);
    EXPECT_EQ(report.exact, static_cast<int>(syllable.phonemes.size())) << syllable.pinyin;
    EXPECT_EQ(report.substituted + report.inserted + report.dropped, 0) << syllable.pinyin;
  }
}

TEST(Align, EspeakQuirksStillAlign) {
  AlignReport qiong;
  Speech spoken;
  const synth::Timeline t = align_spoken(syllables("qiong2"), qiong, &spoken);  // espeak: tS;h u N, no i
  EXPECT_EQ(qiong.inserted, 1);
  // the lost i shares u's interval; q keeps its own
  const std::vector<PhonemeEvent> v = sounds(spoken.events);
  ASSERT_EQ(v.size(), 3U);
  ASSERT_EQ(t.phonemes.size(), 4U);
  EXPECT_NEAR(t.phonemes[0].end_s, v[1].start_s, kExact);
  EXPECT_NEAR(t.phonemes[1].start_s, v[1].start_s, kExact);
  AlignReport shun;
  align_spoken(syllables("shun4"), shun);  // espeak: s. w o- n, o- where @ is
  EXPECT_EQ(shun.substituted, 1);
}

TEST(Align, YiAndWuDropEspeaksGlides) {
  AlignReport report;
  Speech spoken;
  const synth::Timeline t = align_spoken(syllables("yi1 wu3"), report, &spoken);
  ASSERT_EQ(t.phonemes.size(), 2U);  // just i and u, checked by align_spoken
  EXPECT_EQ(report.dropped_glides, 2);
  EXPECT_EQ(report.exact, 2);
  // the glide sounds as the vowel: each vowel starts where espeak's j / w does
  const std::vector<PhonemeEvent> v = sounds(spoken.events);
  ASSERT_EQ(v.size(), 4U);
  EXPECT_EQ(v[0].name, "j");
  EXPECT_EQ(v[2].name, "w");
  EXPECT_NEAR(t.phonemes[0].start_s, v[0].start_s, kExact);
  EXPECT_NEAR(t.phonemes[1].start_s, v[2].start_s, kExact);

  for (const char* text : {"you3", "yu2", "wen2", "ya1"}) {
    AlignReport r;
    align_spoken(syllables(text), r);
    EXPECT_EQ(r.dropped_glides, 1) << text;
  }
}

TEST(Align, MedialGlideIsMatchedNotDropped) {
  for (const char* text : {"jiao1", "gua1", "wo3", "yao1", "zhuang1"}) {
    AlignReport r;
    align_spoken(syllables(text), r);
    EXPECT_EQ(r.dropped_glides, 0) << text;
  }
}

TEST(Align, APauseEndsTheSegmentBeforeIt) {
  // "zhi1, chi1": the comma's pause runs from 300 to 462 ms and belongs to no segment
  const auto events = events_ms({{"ts.", 11},
                                 {"i.", 125},
                                 {"_|", 300},
                                 {"_:", 300},
                                 {"_", 450},
                                 {kEnd.c_str(), 450},
                                 {"ts.h", 462},
                                 {"i.", 585},
                                 {"_|", 759},
                                 {"_:", 759},
                                 {"_", 766},
                                 {kEnd.c_str(), 766}});
  const auto t = align_events(syllables("zhi1 chi1"), events, 0.767);
  ASSERT_TRUE(t) << t.error();
  ASSERT_TRUE(is_valid_timeline(*t, syllables("zhi1 chi1"), 0.767));
  EXPECT_NEAR(t->phonemes[1].end_s, 0.300, kExact);
  EXPECT_NEAR(t->phonemes[2].start_s, 0.462, kExact);
  EXPECT_NEAR(t->phonemes[3].end_s, 0.759, kExact);
}

TEST(Align, FailsNamingTheTextWhenEspeakGaveFarFewerEvents) {
  const auto t = align_events(syllables("zhi1 chi1 zhi1 chi1"), kZhiChi, 0.586);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error(), "align: \"zhi1 chi1 zhi1 chi1\": syllable 3 (\"zhi1\") got no espeak phoneme event");
}

TEST(Align, FailsWithoutSpeechEvents) {
  EXPECT_EQ(align_events(syllables("zhi1"), {}, 0.3).error(), "align: \"zhi1\": espeak reported no phoneme events");
  EXPECT_EQ(align_events(syllables("zhi1"), events_ms({{"_:", 11}, {"_", 18}}), 0.3).error(),
            "align: \"zhi1\": espeak reported no phoneme events");
}

TEST(Align, FailsWhenFewEventsMatch) {
  // what espeak says for "hello": an English switch and English phonemes
  const auto events = events_ms({{"(en)", 0}, {"h", 6}, {"@", 57}, {"l", 130}, {"oU", 208}, {"(cmn)", 326}, {"_:", 333}});
  const auto t = align_events(syllables("zhi1 chi1"), events, 0.34);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error(), "align: \"zhi1 chi1\": only 0 of 4 phonemes match espeak's events");
}

TEST(Align, FailsWhenThePhonemesDoNotFitTheAudio) {
  const auto t = align_events(syllables("zhi1 chi1"), kZhiChi, 0.05);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error(), "align: \"zhi1 chi1\": 4 phonemes do not fit in 0.050 s");
}

TEST(Align, RejectsMalformedInput) {
  EXPECT_EQ(align_events({}, kZhiChi, 0.586).error(), "align: no syllables to time");
  EXPECT_THAT(align_events(syllables("zhi1"), kZhiChi, 0).error(), HasSubstr("is not positive"));
  EXPECT_THAT(align_events(syllables("zhi1"), kZhiChi, std::nan("")).error(), HasSubstr("is not positive"));
  auto empty = syllables("zhi1");
  empty[0].phonemes.clear();
  EXPECT_EQ(align_events(empty, kZhiChi, 0.586).error(), "align: \"zhi1\": syllable 1 (\"zhi1\") has no phonemes");
  auto nan_event = kZhiChi;
  nan_event[1].start_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(align_events(syllables("zhi1 chi1"), nan_event, 0.586).error(), "align: \"zhi1 chi1\": event 2 (\"i.\") has no finite time");
}

TEST(Align, DegenerateEventTimesStillGiveAValidTimeline) {
  const auto s = syllables("zhi1 chi1");
  const auto same = events_ms({{"ts.", 0}, {"i.", 0}, {"ts.h", 0}, {"i.", 0}});
  const auto reversed = events_ms({{"ts.", 400}, {"i.", 300}, {"ts.h", 200}, {"i.", 100}});
  const auto beyond = events_ms({{"ts.", -50}, {"i.", 900}, {"ts.h", 950}, {"i.", 990}, {"_:", 2000}});
  for (const auto& events : {same, reversed, beyond}) {
    const auto t = align_events(s, events, 0.586);
    ASSERT_TRUE(t) << t.error();
    EXPECT_TRUE(is_valid_timeline(*t, s, 0.586));
  }
  // the audio only just fits: every segment gets the minimum
  const auto tight = align_events(s, same, 4 * kMinSegmentS);
  ASSERT_TRUE(tight) << tight.error();
  EXPECT_TRUE(is_valid_timeline(*tight, s, 4 * kMinSegmentS));
}

TEST(Align, RandomEventsNeverBreakTheTimelineInvariants) {
  std::mt19937 rng(20240601);
  std::vector<std::string> junk = {"_|", "_:", "_", "(en)", kEnd, "zz", "", "oU"};
  for (const EspeakMnemonic& m : espeak_mnemonics()) junk.emplace_back(m.mnemonic);
  // one mnemonic per fayin phoneme, to build event lists that are nearly right
  auto mnemonic_of = [](const std::string& id) -> std::string {
    for (const EspeakMnemonic& m : espeak_mnemonics()) {
      if (m.phonemes == id) return std::string(m.mnemonic);
    }
    return "zz";
  };
  const auto& corpus = testing::corpus();
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto index = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  constexpr int kTrials = 3000;
  int aligned = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<text::Syllable> s;
    for (std::size_t k = 1 + index(4); k > 0; --k) s.push_back(corpus[index(corpus.size())]);
    std::vector<PhonemeEvent> events;
    const bool nearly_right = trial % 2 == 0;
    double t = uniform(-0.05, 0.1);
    if (nearly_right) {
      // the right mnemonics, some lost or replaced, junk and markers in between, times mostly rising
      for (const text::Syllable& syl : s) {
        for (const std::string& id : syl.phonemes) {
          const double roll = uniform(0, 1);
          if (roll < 0.8) events.push_back({mnemonic_of(id), t});
          if (roll > 0.9) events.push_back({junk[index(junk.size())], t});
          t += uniform(-0.02, 0.15);
        }
        events.push_back({"_|", t});
      }
      events.push_back({"_:", t});
    } else {
      for (std::size_t k = index(16); k > 0; --k) events.push_back({junk[index(junk.size())], uniform(-0.1, 1.6)});
    }
    const double duration = nearly_right ? uniform(0.5 * t, 1.5 * t + 0.1) : uniform(0.01, 1.5);
    const auto timeline = align_events(s, events, duration);
    if (!timeline) continue;
    ++aligned;
    ASSERT_TRUE(is_valid_timeline(*timeline, s, duration)) << "trial " << trial;
  }
  // most nearly-right lists align; if none did, this test would check nothing
  EXPECT_GT(aligned, kTrials / 4);
}

}  // namespace
}  // namespace fayin::speech
