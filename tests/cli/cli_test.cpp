// The fayin executable as a user runs it: real processes, real files, exit statuses and messages.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "audio/wav.hpp"
#include "support/read_file.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"
#include "synth/sensors.hpp"

namespace fayin {
namespace {

using testing::run_command;

class CliTest : public ::fayin::testing::TempDirTest {
 protected:
  testing::CommandOutput fayin(std::vector<std::string> args) { return run_command(::fayin::testing::fayin_binary(), args, dir_.string()); }
  std::string db() const { return (dir_ / "test.db").string(); }
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

struct CsvFrames {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> comments;
  int column(const std::string& name) const { return static_cast<int>(std::find(header.begin(), header.end(), name) - header.begin()); }
};

CsvFrames parse_csv(const std::string& text) {
  CsvFrames csv;
  for (const std::string& line : split(text, '\n')) {
    if (line.empty()) continue;
    if (line[0] == '#')
      csv.comments.push_back(line);
    else if (csv.header.empty())
      csv.header = split(line, ',');
    else
      csv.rows.push_back(split(line, ','));
  }
  return csv;
}

// The mean of a column over the frames whose phoneme is p.
double mean_while(const CsvFrames& csv, const std::string& p, const std::string& column) {
  const int c = csv.column(column);
  double sum = 0;
  int n = 0;
  for (const auto& row : csv.rows) {
    if (row[1] == p) {
      sum += std::stod(row[c]);
      ++n;
    }
  }
  EXPECT_GT(n, 0) << p;
  return n ? sum / n : 0;
}

TEST_F(CliTest, SynthZhiChiCsvShowsRaisedRetractedTongueTipAndSpreadLips) {
  const auto r = fayin({"synth", "zhī chī", "--format", "csv", "--db", db()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvFrames csv = parse_csv(r.out);
  ASSERT_EQ(csv.header.size(), 2u + 21u);
  EXPECT_EQ(csv.header[2], "tongue_tip.x");
  ASSERT_GT(csv.rows.size(), 50u);
  for (const auto& row : csv.rows) ASSERT_EQ(row.size(), csv.header.size());
  EXPECT_NE(r.out.find("ENGINEERING ESTIMATES"), std::string::npos);
  // Rest is the first frame (silence). During zh the tongue tip is raised and retracted.
  const double rest_tip_z = std::stod(csv.rows[0][csv.column("tongue_tip.z")]);
  const double rest_tip_x = std::stod(csv.rows[0][csv.column("tongue_tip.x")]);
  EXPECT_GT(mean_while(csv, "zh", "tongue_tip.z") - rest_tip_z, 3.0);
  EXPECT_LT(mean_while(csv, "zh", "tongue_tip.x"), rest_tip_x);
  // Lips spread for the vowel: the corners draw back and apart from rest (measured: 1.1 mm back, 0.9 mm
  // out on average over the vowel), and back from the retroflex's protrusion.
  const double rest_corner_x = std::stod(csv.rows[0][csv.column("left_lip_corner.x")]);
  const double rest_corner_y = std::stod(csv.rows[0][csv.column("left_lip_corner.y")]);
  EXPECT_LT(mean_while(csv, "iii", "left_lip_corner.x"), rest_corner_x - 0.8);
  EXPECT_GT(mean_while(csv, "iii", "left_lip_corner.y"), rest_corner_y + 0.6);
  EXPECT_LT(mean_while(csv, "iii", "left_lip_corner.x"), mean_while(csv, "zh", "left_lip_corner.x"));
  // The timeline is listed: zh iii ch iii.
  int timeline_rows = 0;
  for (const std::string& c : csv.comments)
    timeline_rows += c.rfind("# zh\t", 0) == 0 || c.rfind("# ch\t", 0) == 0 || c.rfind("# iii\t", 0) == 0;
  EXPECT_EQ(timeline_rows, 4);
}

TEST_F(CliTest, SynthJsonCarriesTimelineFramesAndProvenance) {
  const auto r = fayin({"synth", "zhi1 chi1", "--format", "json", "--fps", "50", "--model", "paper", "--db", db()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["speaker"]["id"], "default");
  EXPECT_EQ(doc["speaker"]["estimated"], true);
  EXPECT_EQ(doc["model"], "paper");
  EXPECT_EQ(doc["timing"], "espeak");
  ASSERT_EQ(doc["timeline"].size(), 4u);
  EXPECT_EQ(doc["timeline"][0]["phoneme"], "zh");
  const double duration = doc["duration_s"];
  EXPECT_EQ(doc["frames"].size(), static_cast<std::size_t>(duration * 50 + 1e-6) + 1);
  EXPECT_EQ(doc["frames"][0]["positions_mm"].size(), 7u);
  EXPECT_EQ(doc["syllables"][1]["initial"], "ch");
}

TEST_F(CliTest, SynthTimingMatchesWhatSaySpeaks) {
  const auto synth = fayin({"synth", "ni3 hao3", "--format", "json", "--db", db()});
  const auto say = fayin({"say", "ni3 hao3", "--out", (dir_ / "nihao.wav").string()});
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  ASSERT_EQ(say.exit_code, 0) << say.err;
  const auto doc = nlohmann::json::parse(synth.out);
  std::vector<std::vector<std::string>> said;
  for (const std::string& line : split(say.out, '\n'))
    if (!line.empty() && line[0] != '#') said.push_back(split(line, '\t'));
  ASSERT_EQ(said.size(), doc["timeline"].size());
  for (std::size_t i = 0; i < said.size(); ++i) {
    EXPECT_EQ(said[i][0], doc["timeline"][i]["phoneme"]);
    EXPECT_NEAR(std::stod(said[i][1]), doc["timeline"][i]["start_s"].get<double>(), 0.0035) << i;
  }
}

TEST_F(CliTest, SynthSvgIsAPlotNamingTheEstimate) {
  const auto out = (dir_ / "zhi.svg").string();
  const auto r = fayin({"synth", "zhī", "--format", "svg", "--out", out, "--db", db()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = testing::read_file(out);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("ENGINEERING ESTIMATES"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  std::size_t polylines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++polylines;
  EXPECT_EQ(polylines, 21u);  // x, y, z of seven sensors
}

TEST_F(CliTest, SynthCreatesAndMigratesANewStore) {
  ASSERT_FALSE(std::filesystem::exists(db()));
  ASSERT_EQ(fayin({"synth", "a1", "--timing", "table", "--db", db()}).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(db()));
  ASSERT_EQ(fayin({"synth", "a1", "--timing", "table", "--db", db()}).exit_code, 0) << "a second run reuses it";
}

TEST_F(CliTest, BadInputExitsTwoWithOneLineNamingIt) {
  struct Case {
    std::vector<std::string> args;
    std::string mention;
  };
  const std::vector<Case> cases = {
      {{"synth", "zhi1 zhx1", "--db", db()}, "zhx1"},
      {{"synth", "zhi1", "--model", "fancy", "--db", db()}, "fancy"},
      {{"synth", "zhi1", "--format", "xml", "--db", db()}, "xml"},
      {{"synth", "zhi1", "--fps", "0", "--db", db()}, "fps"},
      {{"synth", "zhi1", "--speaker", "clinic-7", "--db", db()}, "clinic-7"},
      {{"synth", "zhi1", "--timing", "magic", "--db", db()}, "magic"},
      {{"synth", "zhi1", "--rate", "9", "--db", db()}, "rate"},
      {{"synth", "zha\u0304n1", "--db", db()}, "zha"},
      {{"synth", "zhan\u0304", "--db", db()}, "zhan"},
      {{"say", "zhi1"}, "--out"},
      {{"frobnicate"}, "frobnicate"},
  };
  for (const Case& c : cases) {
    const auto r = fayin(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.mention << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.mention), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST_F(CliTest, ControlCharactersInTheInputAreEscapedInTheMessage) {
  const auto r = fayin({"synth", "zhi1\x1b[31mred", "--db", db()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("U+001B"), std::string::npos) << r.err;
}

TEST_F(CliTest, ATypoCreatesNoStore) {
  EXPECT_EQ(fayin({"synth", "zhx1", "--db", db()}).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(db()));
}

TEST_F(CliTest, OutOfRangeConstantsAreBadInputNeverNaN) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--c", "inf"}, {"--c", "0"}, {"--epsilon", "1"}, {"--epsilon", "nan"}, {"--fps", "1e308"}, {"--rate", "nan"}}) {
    std::vector<std::string> full = {"synth", "zhi1", "--model", "paper", "--db", db()};
    full.insert(full.end(), args.begin(), args.end());
    const auto r = fayin(full);
    EXPECT_EQ(r.exit_code, 2) << args[0] << " " << args[1] << ": " << r.err;
    EXPECT_EQ(r.out.find("nan"), std::string::npos);
    EXPECT_LT(r.err.size(), 200u) << r.err;
  }
}

TEST_F(CliTest, EqOneAxesAreXzOrXyz) {
  for (const char* axes : {"xz", "xyz"})
    EXPECT_EQ(fayin({"synth", "zhi1", "--model", "paper", "--eq1-axes", axes, "--db", db()}).exit_code, 0) << axes;
  const auto r = fayin({"synth", "zhi1", "--model", "paper", "--eq1-axes", "xy", "--db", db()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "fayin: --eq1-axes: 'xy' is not one of xz, xyz\n");
}

TEST_F(CliTest, LongTextIsSpokenWhole) {
  // espeak-ng drops the end of a clause after ~130 syllables; fayin speaks in chunks.
  std::string text;
  for (int i = 0; i < 150; ++i) text += i % 2 ? "chi1 " : "zhi1 ";
  const auto r = fayin({"synth", text, "--format", "json", "--fps", "10", "--db", db()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["timing"], "espeak");
  ASSERT_EQ(doc["timeline"].size(), 300u);
  EXPECT_EQ(doc["timeline"].back()["syllable"], 149);
  EXPECT_LE(doc["timeline"].back()["end_s"].get<double>(), doc["duration_s"].get<double>());
}

TEST_F(CliTest, TooManySyllablesIsBadInputNamingTheLimit) {
  std::string text;
  for (int i = 0; i < 300; ++i) text += "a1 ";
  const auto r = fayin({"synth", text, "--db", db()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("300 syllables"), std::string::npos) << r.err;
}

TEST_F(CliTest, OutputThatCannotBeWrittenIsAFailure) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "needs /dev/full";
  const auto r =
      testing::run_command("/bin/sh", {"-c", std::string("exec '") + ::fayin::testing::fayin_binary() + "' parse zhi1 > /dev/full"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("standard output"), std::string::npos) << r.err;
  const auto missing = fayin({"synth", "zhi1", "--out", (dir_ / "no" / "x.csv").string(), "--db", db()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("No such file"), std::string::npos) << missing.err;
}

TEST_F(CliTest, UnknownTokenErrorGivesItsColumn) {
  const auto r = fayin({"synth", "zhi1 zhx1", "--db", db()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("column 6"), std::string::npos) << r.err;
}

TEST_F(CliTest, UnwritableStoreIsAMachineFailure) {
  const auto r = fayin({"synth", "zhi1", "--db", (dir_ / "no-such-dir" / "x.db").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
}

TEST_F(CliTest, SayWritesAudibleMandarinAndItsTimeline) {
  const auto wav = (dir_ / "zhichi.wav").string();
  const auto r = fayin({"say", "zhī chī", "--out", wav});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto audio = audio::read_wav(wav);
  ASSERT_TRUE(audio.has_value()) << audio.error();
  EXPECT_EQ(audio->sample_rate_hz, 22050);
  EXPECT_GT(audio::duration_s(*audio), 0.4);
  double energy = 0;
  for (std::int16_t s : audio->samples) energy += static_cast<double>(s) * s;
  const double rms = std::sqrt(energy / static_cast<double>(audio->samples.size()));
  EXPECT_GT(rms, 500.0) << "audible speech, not silence";
  EXPECT_NE(r.out.find("zh\t"), std::string::npos);
  EXPECT_NE(r.out.find("ch\t"), std::string::npos);
}

TEST_F(CliTest, EveryFinalOfTheInventoryIsSpokenAndAligned) {
  // One syllable per final, including ê and er, all spoken by espeak-ng and aligned phoneme by phoneme.
  const auto r = fayin({"say",
                        "a1 o1 e1 ê1 yi1 wu1 yu1 zi1 zhi1 er2 ai1 ei1 ao1 ou1 ya1 ye1 wa1 wo1 yue1 yao1 you1 wai1 "
                        "wei1 an1 yan1 wan1 yuan1 en1 yin1 wen1 yun1 ang1 yang1 wang1 eng1 ying1 weng1 tong1 yong1",
                        "--out", (dir_ / "finals.wav").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("E\t"), std::string::npos) << "ê is spoken as [ɛ]";
}

TEST_F(CliTest, HanziAndMixedInputSynthesize) {
  const auto r = fayin({"parse", "你好 ma5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ni3"), std::string::npos);
  EXPECT_NE(r.out.find("hao3"), std::string::npos);
  EXPECT_NE(r.out.find("ma5"), std::string::npos);
  EXPECT_EQ(fayin({"synth", "吃饭", "--timing", "table", "--db", db()}).exit_code, 0);
}

TEST_F(CliTest, HelpForEverySubcommand) {
  for (const std::string sub : {"synth", "say", "parse"}) {
    const auto r = fayin({sub, "--help"});
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find(sub), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--"), std::string::npos) << r.out;
  }
  const auto top = fayin({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  for (const char* sub : {"synth", "say", "parse"}) EXPECT_NE(top.out.find(sub), std::string::npos);
}

}  // namespace
}  // namespace fayin
