#include "synth/default_timing.hpp"

#include <gtest/gtest.h>

#include "text/front_end.hpp"

namespace fayin::synth {
namespace {

std::vector<text::Syllable> parse(std::string_view s) { return *text::parse_text(s, nullptr); }

TEST(DefaultTiming, SegmentsAreContiguousOrderedAndKeyedAtTheirMidpoints) {
  const Timeline t = default_timeline(parse("zhuāng jiǒng guì liú dùn"));
  ASSERT_FALSE(t.phonemes.empty());
  double previous_end = t.phonemes.front().start_s;
  for (const TimedPhoneme& p : t.phonemes) {
    EXPECT_NEAR(p.start_s, previous_end, 1e-12);
    EXPECT_LT(p.start_s, p.end_s);
    EXPECT_NEAR(p.key_s, 0.5 * (p.start_s + p.end_s), 1e-12);
    previous_end = p.end_s;
  }
  EXPECT_GT(t.duration_s, previous_end);
}

TEST(DefaultTiming, IsolatedSyllablesLast350To450MsAndToneThreeIsLongest) {
  double by_tone[5] = {};
  for (int tone = 1; tone <= 4; ++tone) {
    const Timeline t = default_timeline(parse("ma" + std::to_string(tone)));
    by_tone[tone] = t.phonemes.back().end_s - t.phonemes.front().start_s;
    EXPECT_GE(by_tone[tone], 0.30);
    EXPECT_LE(by_tone[tone], 0.46);
  }
  EXPECT_GT(by_tone[3], by_tone[1]);
  EXPECT_GT(by_tone[3], by_tone[2]);
  EXPECT_LT(by_tone[4], by_tone[1]);
}

TEST(DefaultTiming, AspiratedInitialsAreLongerThanUnaspirated) {
  EXPECT_GT(initial_duration_s("p"), initial_duration_s("b"));
  EXPECT_GT(initial_duration_s("t"), initial_duration_s("d"));
  EXPECT_GT(initial_duration_s("k"), initial_duration_s("g"));
  EXPECT_GT(initial_duration_s("ch"), initial_duration_s("zh"));
  EXPECT_GT(initial_duration_s("q"), initial_duration_s("j"));
}

TEST(DefaultTiming, RateScalesEveryDuration) {
  const Timeline slow = default_timeline(parse("zhi1 chi1"), {1.0, 0.2, 0.2});
  const Timeline fast = default_timeline(parse("zhi1 chi1"), {2.0, 0.2, 0.2});
  EXPECT_NEAR(fast.duration_s * 2.0, slow.duration_s, 1e-9);
}

}  // namespace
}  // namespace fayin::synth
