// The phone sets' critical sensors (data/phone_sets/*.tsv, compiled in) and their use at import.
#include <gtest/gtest.h>

#include "ema/critical_sensors.hpp"
#include "embedded.hpp"
#include "synth/speaker_table.hpp"

namespace fayin::ema {
namespace {

using synth::Sensor;

double at(const synth::PerSensor& d, Sensor s) { return d(static_cast<int>(s)); }

TEST(CriticalSensors, EveryCompiledTableParses) {
  ASSERT_EQ(phone_set_files().size(), 2u);
  for (const EmbeddedFile& f : phone_set_files()) {
    auto table = parse_critical_table(f.bytes, f.name);
    ASSERT_TRUE(table) << table.error();
    EXPECT_GT(table->size(), 38u) << f.name;
  }
  EXPECT_NE(critical_table("arpabet"), nullptr);
  EXPECT_NE(critical_table("mocha"), nullptr);
  EXPECT_EQ(critical_table("greek-words"), nullptr);
  EXPECT_EQ(critical_table("mandarin"), nullptr);
}

TEST(CriticalSensors, EachPlaceHoldsItsArticulator) {
  const CriticalTable& arpabet = *critical_table("arpabet");
  const auto b = *critical_dominance(arpabet, "B");
  EXPECT_EQ(at(b, Sensor::upper_lip), 1.0);
  EXPECT_EQ(at(b, Sensor::lower_lip), 1.0);
  EXPECT_EQ(at(b, Sensor::left_lip_corner), 1.0);
  EXPECT_EQ(at(b, Sensor::tongue_tip), kImportedNonCriticalDominance);
  const auto s = *critical_dominance(arpabet, "S");
  EXPECT_EQ(at(s, Sensor::tongue_tip), 1.0);
  EXPECT_EQ(at(s, Sensor::tongue_body), kImportedNonCriticalDominance);
  EXPECT_EQ(at(s, Sensor::lower_lip), kImportedNonCriticalDominance);
  const auto k = *critical_dominance(arpabet, "K");
  EXPECT_EQ(at(k, Sensor::tongue_body), 1.0);
  EXPECT_EQ(at(k, Sensor::tongue_root), 1.0);
  EXPECT_EQ(at(k, Sensor::tongue_tip), kImportedNonCriticalDominance);
  // A stress digit is ignored; a rounded vowel holds the lips too, an unrounded one does not.
  const auto uw = *critical_dominance(arpabet, "UW1");
  EXPECT_EQ(at(uw, Sensor::lower_lip), 1.0);
  EXPECT_EQ(at(*critical_dominance(arpabet, "AH0"), Sensor::lower_lip), kImportedNonCriticalDominance);
  EXPECT_EQ(*critical_dominance(arpabet, "HH"), synth::PerSensor::Constant(kImportedNonCriticalDominance));
  EXPECT_FALSE(critical_dominance(arpabet, "XX"));
  const CriticalTable& mocha = *critical_table("mocha");
  EXPECT_EQ(at(*critical_dominance(mocha, "f"), Sensor::lower_lip), 1.0);
  EXPECT_EQ(at(*critical_dominance(mocha, "f"), Sensor::upper_lip), kImportedNonCriticalDominance);
  EXPECT_EQ(at(*critical_dominance(mocha, "@"), Sensor::tongue_body), 1.0);
}

TEST(CriticalSensors, ErrorsNameTheLine) {
  EXPECT_EQ(parse_critical_table("# c\nphone\tipa\tplace\n", "t.tsv").error(), "t.tsv: line 2: header must be: phone ipa place critical");
  const std::string header = "phone\tipa\tplace\tcritical\n";
  EXPECT_EQ(parse_critical_table(header + "s\ts\talveolar\ttongue\n", "t.tsv").error(),
            "t.tsv: line 2: critical sensor 'tongue' is unknown");
  EXPECT_EQ(parse_critical_table(header + "s\ts\ttongue_tip\n", "t.tsv").error(), "t.tsv: line 2: expected 4 fields, found 3");
  EXPECT_EQ(parse_critical_table(header + "s\ts\ta\ttongue_tip\ns\ts\ta\t-\n", "t.tsv").error(), "t.tsv: line 3: phone 's' appears twice");
  EXPECT_EQ(parse_critical_table("", "t.tsv").error(), "t.tsv: no header row");
}

}  // namespace
}  // namespace fayin::ema
