// Every label format gives the same segments for the same content; errors name the line.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <utility>

#include "ema/labels.hpp"
#include "ema_fixture.hpp"

namespace fayin::ema {
namespace {

void expect_three(const std::expected<std::vector<Segment>, EmaError>& got) {
  ASSERT_TRUE(got) << got.error().message;
  ASSERT_EQ(got->size(), 3u);
  EXPECT_EQ((*got)[0].label, "sil");
  EXPECT_EQ((*got)[1].label, "dh");
  EXPECT_EQ((*got)[2].label, "i");
  EXPECT_NEAR((*got)[1].start_s, 0.35, 1e-12);
  EXPECT_NEAR((*got)[1].end_s, 0.42, 1e-12);
  EXPECT_NEAR((*got)[2].end_s, 0.5, 1e-12);
}

TEST(Labels, MochaLabSeconds) { expect_three(read_labels("0 0.35 sil\n0.35 0.42 dh\n0.42 0.5 i\n", "a.lab", LabelFormat::mocha_lab)); }

TEST(Labels, HtkHundredNanosecondUnits) {
  expect_three(read_labels("0 3500000 sil\n3500000 4200000 dh -12.5\n4200000 5000000 i\n", "a.htk", LabelFormat::htk));
}

TEST(Labels, XlabelEndTimesAfterHashLine) {
  expect_three(
      read_labels("signal a\ntype 0\ncolor 121\nfont -misc\nseparator ;\nnfields 1\n#\n 0.35 121 sil\n 0.42 121 dh\n"
                  " 0.5 121 i\n",
                  "a.xlab", LabelFormat::xlabel));
}

TEST(Labels, TextGridLongAndShortFormsAgree) {
  const char* long_form = R"(File type = "ooTextFile"
Object class = "TextGrid"

xmin = 0
xmax = 0.5
tiers? <exists>
size = 2
item []:
    item [1]:
        class = "TextTier"
        name = "events"
        xmin = 0
        xmax = 0.5
        points: size = 1
        points [1]:
            number = 0.1
            mark = "click"
    item [2]:
        class = "IntervalTier"
        name = "phones"
        xmin = 0
        xmax = 0.5
        intervals: size = 4
        intervals [1]:
            xmin = 0
            xmax = 0.35
            text = "sil"
        intervals [2]:
            xmin = 0.35
            xmax = 0.42
            text = "dh"
        intervals [3]:
            xmin = 0.42
            xmax = 0.5
            text = "i"
        intervals [4]:
            xmin = 0.5
            xmax = 0.5
            text = ""
)";
  const char* short_form =
      "\"ooTextFile\"\n\"TextGrid\"\n0\n0.5\n<exists>\n1\n\"IntervalTier\"\n\"phones\"\n0\n0.5\n3\n"
      "0\n0.35\n\"sil\"\n0.35\n0.42\n\"dh\"\n0.42\n0.5\n\"i\"\n";
  expect_three(read_labels(long_form, "long.TextGrid", LabelFormat::textgrid, "phones"));
  expect_three(read_labels(long_form, "long.TextGrid", LabelFormat::textgrid));  // first interval tier
  expect_three(read_labels(short_form, "short.TextGrid", LabelFormat::textgrid));
  auto missing = read_labels(short_form, "short.TextGrid", LabelFormat::textgrid, "words");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no IntervalTier named \"words\""), std::string::npos);
}

TEST(Labels, CarstensTagPairsBracketSegments) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto got = read_labels(testing::read_file(testing::shared_ema() / "ag501-greek" / "0021-tags.txt"), "0021-tags.txt",
                         LabelFormat::carstens_tags, "", {"a", "b", "spala"});
  ASSERT_TRUE(got) << got.error().message;
  ASSERT_EQ(got->size(), 8u);
  EXPECT_EQ((*got)[2].label, "spala");  // README: spala = 6.455-7.382 s in 0021
  EXPECT_DOUBLE_EQ((*got)[2].start_s, 6.455);
  EXPECT_DOUBLE_EQ((*got)[2].end_s, 7.382);
  EXPECT_EQ((*got)[6].label, "Tag13-Tag14");  // skavi = 15.328-16.315 s
  EXPECT_DOUBLE_EQ((*got)[6].start_s, 15.328);
}

TEST(Labels, RealMochaLabel) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto got = read_labels(testing::read_file(testing::shared_ema() / "mocha-timit-fsew0" / "fsew0_001.lab"), "fsew0_001.lab",
                         LabelFormat::mocha_lab);
  ASSERT_TRUE(got) << got.error().message;
  ASSERT_EQ(got->size(), 18u);
  EXPECT_EQ((*got)[3].label, "dh");
  EXPECT_DOUBLE_EQ(got->back().end_s, 2.2);
}

TEST(Labels, ErrorsNameTheLine) {
  auto bad = read_labels("0 0.3 sil\n0.3 x dh\n", "bad.lab", LabelFormat::mocha_lab);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "ema: bad.lab: line 2: expected \"start end label\"");
  auto overlap = read_labels("0 0.3 sil\n0.2 0.4 dh\n", "o.lab", LabelFormat::mocha_lab);
  ASSERT_FALSE(overlap);
  EXPECT_NE(overlap.error().message.find("o.lab: line 2: segment starts at 0.2 s"), std::string::npos);
  auto no_hash = read_labels("signal a\n 0.3 121 sil\n", "x.xlab", LabelFormat::xlabel);
  ASSERT_FALSE(no_hash);
  EXPECT_NE(no_hash.error().message.find("expected a header ended by a line \"#\""), std::string::npos);
}

// fuzz/corpus/labels/regression-textgrid-count-nan: a NaN interval count was converted to int (undefined).
TEST(Labels, TextGridCountsMustBeWholeNumbers) {
  const auto grid = [](std::string_view tiers, std::string_view intervals) {
    return "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n0.4\n<exists>\n" + std::string(tiers) +
           "\n\"IntervalTier\"\n\"words\"\n0\n0.4\n" + std::string(intervals) + "\n0\n0.4\n\"a\"\n";
  };
  ASSERT_TRUE(read_labels(grid("1", "1"), "ok.TextGrid", LabelFormat::textgrid));
  const std::pair<const char*, const char*> cases[] = {{"1", "nan"}, {"1", "1e30"}, {"1", "2.5"}, {"1", "-1"}, {"nan", "1"}, {"3e9", "1"}};
  for (const auto& [tiers, intervals] : cases) {
    auto bad = read_labels(grid(tiers, intervals), "bad.TextGrid", LabelFormat::textgrid);
    ASSERT_FALSE(bad) << tiers << " " << intervals;
    EXPECT_NE(bad.error().message.find("(a whole number 0-10000000)"), std::string::npos) << bad.error().message;
    EXPECT_NE(bad.error().message.find("ema: bad.TextGrid: line "), std::string::npos) << bad.error().message;
  }
}

}  // namespace
}  // namespace fayin::ema
