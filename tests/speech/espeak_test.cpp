#include "speech/espeak.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "speech/espeak_mnemonics.hpp"
#include "speech/testing_corpus.hpp"

namespace fayin::speech {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// espeak reports positions in whole ms and jitters by 1 ms between calls; 15 ms is well under the
// shortest phoneme and still catches a changed voice or rate.
constexpr double kEventToleranceS = 0.015;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif

std::vector<PhonemeEvent> sounds(const std::vector<PhonemeEvent>& events) {
  std::vector<PhonemeEvent> out;
  for (const PhonemeEvent& e : events) {
    if (!is_espeak_marker(e.name)) out.push_back(e);
  }
  return out;
}

std::vector<std::string> names(const std::vector<PhonemeEvent>& events) {
  std::vector<std::string> out;
  for (const PhonemeEvent& e : events) out.push_back(e.name);
  return out;
}

double rms(const audio::Audio& a) {
  double sum = 0;
  for (std::int16_t s : a.samples) sum += static_cast<double>(s) * s;
  return a.samples.empty() ? 0 : std::sqrt(sum / static_cast<double>(a.samples.size()));
}

long resident_bytes() {
  long pages = 0;
  long resident = 0;
  std::ifstream("/proc/self/statm") >> pages >> resident;
  return resident * sysconf(_SC_PAGESIZE);
}

// Designated initializers would do, but g++ 12 warns about the members they leave out.
SpeakOptions at_rate(int rate_wpm) {
  SpeakOptions o;
  o.rate_wpm = rate_wpm;
  return o;
}

Speech must_speak(const std::string& text, const SpeakOptions& options = {}) {
  auto s = speak(text, options);
  EXPECT_TRUE(s) << s.error();
  return s ? std::move(*s) : Speech{};
}

TEST(Speak, ZhiChiIsAudibleAt22050Hz) {
  const Speech s = must_speak("zhi1 chi1");
  EXPECT_EQ(s.audio.sample_rate_hz, 22050);
  EXPECT_GT(duration_s(s.audio), 0.3);
  EXPECT_LT(duration_s(s.audio), 1.5);
  // espeak's speech has an RMS near 3000 (of 32767); silence and near-silence are below 100.
  EXPECT_GT(rms(s.audio), 1000.0);
}

TEST(Speak, ZhiChiEventsMatchTheMeasuredTimes) {
  // Measured on espeak-ng 1.51: ts. 11 ms, i. 125, ts.h 281, i. 404, end 586; tones give no events.
  const Speech s = must_speak("zhi1 chi1");
  EXPECT_THAT(names(s.events), ElementsAre("ts.", "i.", "_|", "ts.h", "i.", "_|", "_:", "_", kClauseEndEvent));
  const std::vector<PhonemeEvent> v = sounds(s.events);
  ASSERT_EQ(v.size(), 4U);
  EXPECT_NEAR(v[0].start_s, 0.011, kEventToleranceS);
  EXPECT_NEAR(v[1].start_s, 0.125, kEventToleranceS);
  EXPECT_NEAR(v[2].start_s, 0.281, kEventToleranceS);
  EXPECT_NEAR(v[3].start_s, 0.404, kEventToleranceS);
  EXPECT_NEAR(s.events.back().start_s, 0.586, kEventToleranceS);
  EXPECT_NEAR(duration_s(s.audio), 0.586, kEventToleranceS);
}

TEST(Speak, EventsOfEveryCorpusSyllableAreInTheMnemonicTable) {
  auto known = [](const std::string& name) {
    for (const EspeakMnemonic& m : espeak_mnemonics()) {
      if (m.mnemonic == name) return true;
    }
    return false;
  };
  for (const text::Syllable& syllable : testing::corpus()) {
    const Speech s = must_speak(syllable.pinyin);
    for (const PhonemeEvent& e : sounds(s.events)) EXPECT_TRUE(known(e.name)) << syllable.pinyin << ": " << e.name;
  }
}

TEST(Speak, SlowerRateGivesLongerSpeech) {
  const double slow = duration_s(must_speak("zhi1 chi1", at_rate(kMinRateWpm)).audio);
  const double normal = duration_s(must_speak("zhi1 chi1").audio);
  const double fast = duration_s(must_speak("zhi1 chi1", at_rate(300)).audio);
  EXPECT_GT(slow, 1.5 * normal);
  EXPECT_GT(normal, 1.5 * fast);
  // and the rate does not stick to later calls
  EXPECT_NEAR(duration_s(must_speak("zhi1 chi1").audio), normal, kEventToleranceS);
}

TEST(Speak, RejectsARateOutsideEspeaksRange) {
  for (int rate : {kMinRateWpm - 1, kMaxRateWpm + 1, 0}) {
    const auto s = speak("zhi1", at_rate(rate));
    ASSERT_FALSE(s) << rate;
    EXPECT_THAT(s.error(), HasSubstr("rate " + std::to_string(rate) + " wpm is outside 80-450"));
  }
}

TEST(Speak, NamesAMissingVoice) {
  SpeakOptions options;
  options.voice = "no-such-voice";
  const auto s = speak("zhi1", options);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), "espeak: voice \"no-such-voice\" not found in the espeak-ng data");
  // and the pinyin voice still works afterwards
  EXPECT_TRUE(speak("zhi1"));
}

TEST(Speak, RejectsEmptyOversizedAndNulText) {
  EXPECT_EQ(speak("").error(), "espeak: empty text");
  EXPECT_EQ(speak(" \t\n").error(), "espeak: empty text");
  EXPECT_THAT(speak(std::string(kMaxSpeakTextBytes + 1, 'a')).error(), HasSubstr("exceeds the limit of 4096"));
  EXPECT_THAT(speak(std::string("zhi1\0chi1", 9)).error(), HasSubstr("\"zhi1\": text contains a NUL byte"));
}

TEST(Speak, RejectsADataPathThatIsNotADirectory) {
  SpeakOptions options;
  options.data_path = "/nonexistent-fayin-espeak-data";
  const auto s = speak("zhi1", options);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), "espeak: data path \"/nonexistent-fayin-espeak-data\" is not a directory");
}

TEST(Speak, RejectsAnotherDataPathAfterInitialization) {
  must_speak("zhi1");  // initializes espeak with its default data
  SpeakOptions options;
  options.data_path = ::testing::TempDir();
  const auto s = speak("zhi1", options);
  ASSERT_FALSE(s);
  EXPECT_THAT(s.error(), HasSubstr("given after espeak was initialized with its default path"));
}

TEST(Speak, RepeatedCallsDoNotDriftOrLeak) {
  const Speech first = must_speak("zhi1 chi1");
  for (int i = 0; i < 5; ++i) must_speak("zhi1 chi1");  // let the allocator settle
  const long resident_before = resident_bytes();
  // espeak's wave generator carries phase between calls: events move by +-1 ms and the audio by a few
  // samples, but nothing accumulates.
  constexpr double kJitterS = 0.002;
  for (int i = 0; i < 100; ++i) {
    const Speech s = must_speak("zhi1 chi1");
    ASSERT_EQ(names(s.events), names(first.events)) << "call " << i;
    for (std::size_t e = 0; e < s.events.size(); ++e)
      ASSERT_NEAR(s.events[e].start_s, first.events[e].start_s, kJitterS) << "call " << i << " event " << e;
    ASSERT_NEAR(duration_s(s.audio), duration_s(first.audio), kJitterS) << "call " << i;
    ASSERT_NEAR(rms(s.audio), rms(first.audio), 0.02 * rms(first.audio)) << "call " << i;
  }
  // 100 leaked clips of 26 KB would be 2.6 MB. AddressSanitizer quarantines freed memory, so the
  // resident size means nothing there; its leak checker reports leaks at exit instead.
  if (!kAddressSanitizer) { EXPECT_LT(resident_bytes() - resident_before, 1L << 20); }
}

TEST(Speak, ConcurrentCallsAreSerializedAndCorrect) {
  const std::vector<std::string> expected = names(must_speak("ni3 hao3 ma5").events);
  constexpr int kThreads = 4;
  constexpr int kCallsPerThread = 5;
  std::vector<std::vector<std::vector<std::string>>> got(kThreads);
  {
    std::vector<std::jthread> threads;
    for (auto& g : got) {
      threads.emplace_back([&g] {
        for (int i = 0; i < kCallsPerThread; ++i) {
          const auto s = speak("ni3 hao3 ma5");
          g.push_back(s ? names(s->events) : std::vector<std::string>{s.error()});
        }
      });
    }
  }
  for (const auto& g : got) {
    ASSERT_EQ(g.size(), static_cast<std::size_t>(kCallsPerThread));
    for (const auto& n : g) EXPECT_EQ(n, expected);
  }
}

}  // namespace
}  // namespace fayin::speech
