#include "synth/speaker_table.hpp"
#include "support/paths.hpp"
#include "support/read_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace fayin::synth {
namespace {

const std::string kTable = ::fayin::testing::source_dir() + "/data/default_speaker/targets.tsv";

TEST(SpeakerTable, ProjectTableParsesWithRestAndDominance) {
  auto speaker = parse_speaker_table(::fayin::testing::read_file(kTable), "targets.tsv");
  ASSERT_TRUE(speaker.has_value()) << speaker.error();
  EXPECT_EQ(speaker->targets.size(), 34u);
  EXPECT_DOUBLE_EQ(speaker->rest_mm(static_cast<int>(Sensor::upper_lip), 0), 12.0);
  const PhonemeTarget& b = speaker->targets.at("b");
  EXPECT_EQ(b.dominance(static_cast<int>(Sensor::upper_lip)), 1.0);
  EXPECT_EQ(b.dominance(static_cast<int>(Sensor::tongue_body)), kNonCriticalDominance);
  // zh raises and retracts the tongue tip.
  const PhonemeTarget& zh = speaker->targets.at("zh");
  EXPECT_GT(zh.displacement_mm(static_cast<int>(Sensor::tongue_tip), 2), 5.0);
  EXPECT_LT(zh.displacement_mm(static_cast<int>(Sensor::tongue_tip), 0), 0.0);
}

TEST(SpeakerTable, RoundedVowelDrawsTheCornersTogetherSpreadVowelPullsThemApart) {
  auto speaker = parse_speaker_table(::fayin::testing::read_file(kTable), "targets.tsv");
  ASSERT_TRUE(speaker.has_value());
  const auto r = static_cast<int>(Sensor::right_lip_corner);
  const auto l = static_cast<int>(Sensor::left_lip_corner);
  auto width_change = [&](const char* p) {
    const Pose& d = speaker->targets.at(p).displacement_mm;
    return d(l, 1) - d(r, 1);
  };
  EXPECT_LT(width_change("u"), -4.0);
  EXPECT_GT(width_change("i"), 3.0);
}

TEST(SpeakerTable, ErrorsNameTheLineAndTheProblem) {
  const std::string header = ::fayin::testing::read_file(kTable).substr(0, ::fayin::testing::read_file(kTable).find("\nrest"));
  auto short_row = parse_speaker_table(header + "\nrest\t-\t1\t2\n", "t.tsv");
  ASSERT_FALSE(short_row.has_value());
  const auto rest_line = std::count(header.begin(), header.end(), '\n') + 2;
  EXPECT_NE(short_row.error().find("t.tsv: line " + std::to_string(rest_line) + ": expected 24 fields, found 4"), std::string::npos)
      << short_row.error();

  std::string bad = ::fayin::testing::read_file(kTable);
  const auto b_tip_x = bad.find("\nb\tp\t") + 5;
  bad.replace(b_tip_x, bad.find('\t', b_tip_x) - b_tip_x, "X");
  auto not_number = parse_speaker_table(bad, "t.tsv");
  ASSERT_FALSE(not_number.has_value());
  EXPECT_NE(not_number.error().find("'X' is not a number"), std::string::npos) << not_number.error();

  EXPECT_FALSE(parse_speaker_table("# only a comment\n", "t.tsv").has_value());
}

}  // namespace
}  // namespace fayin::synth
