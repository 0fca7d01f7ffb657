// fayin import and fayin eval on the real data sets: exit codes, one-line errors, Table-1 output, plots.
#include <gtest/gtest.h>

#include <filesystem>

#include "ema_fixture.hpp"
#include "support/run_command.hpp"

namespace fayin::testing {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("fayin_ema_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::string manifest(const std::string& name) { return std::string(FAYIN_SOURCE_DIR) + "/data/manifests/" + name; }

TEST(EmaCli, ImportAndEvalMocha) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = scratch("mocha.db").string();
  std::filesystem::remove(db);
  const std::string file = (shared_ema() / "mocha-timit-fsew0" / "fsew0_001.ema").string();
  auto imported = run_command(FAYIN_BINARY, {"import", "--db", db, "--speaker", "fsew0", "--manifest", manifest("mocha-fsew0.json"), file});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.err.find("import: [########################] 1/1 fsew0_001.ema: 966 frames"), std::string::npos) << imported.err;
  EXPECT_NE(imported.out.find("not recorded (zero displacement, excluded from RMS): right_lip_corner, left_lip_corner"),
            std::string::npos);
  auto again = run_command(FAYIN_BINARY, {"import", "--db", db, "--speaker", "fsew0", "--manifest", manifest("mocha-fsew0.json"), file});
  ASSERT_EQ(again.exit_code, 0) << again.err;

  const std::string plot = scratch("fig3.svg").string();
  auto eval = run_command(FAYIN_BINARY, {"eval", "--db", db, "--speaker", "fsew0", "--model", "cm", "--plot", plot});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("not comparable with the paper's Mandarin Table 1"), std::string::npos);
  EXPECT_NE(eval.out.find("fsew0_001"), std::string::npos);
  EXPECT_NE(eval.out.find("T1.x"), std::string::npos);
  EXPECT_EQ(eval.out.find("L1.x"), std::string::npos);  // MOCHA has no lip corners
  const std::string svg = slurp(plot);
  EXPECT_EQ(svg.rfind("<svg xmlns=", 0), 0u);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);

  auto csv = run_command(FAYIN_BINARY, {"eval", "--db", db, "--speaker", "fsew0", "--model", "paper", "--format", "csv"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("utterance,model,sensor,label,axis,rms_mm,frames\n", 0), 0u);
  EXPECT_NE(csv.out.find("fsew0_001,paper,tongue_tip,T1,x,"), std::string::npos);
}

TEST(EmaCli, BadInputsExitTwoWithOneLine) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = scratch("bad.db").string();
  const std::string truncated = scratch("cut.pos").string();
  {
    std::string bytes = slurp(shared_ema() / "artk-format-fixtures" / "ag500.pos");
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, 1000);
  }
  auto bad = run_command(FAYIN_BINARY, {"import", "--db", db, "--speaker", "x", truncated});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "fayin: ema: cut.pos: byte 672: truncated frame 2 (expected 336 bytes of 12 channels x 7 float32, 328 left)\n");
  auto missing = run_command(FAYIN_BINARY, {"import", "--db", db, "--speaker", "x", "--manifest", "/nonexistent.json", truncated});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "fayin: --manifest: ema: /nonexistent.json: cannot open\n");
  auto def = run_command(FAYIN_BINARY, {"import", "--db", db, "--speaker", "default", truncated});
  EXPECT_EQ(def.exit_code, 2);
  auto none = run_command(FAYIN_BINARY, {"eval", "--db", db, "--speaker", "default"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err, "fayin: --speaker: speaker 'default' has no recordings (fayin import first)\n");
  auto model = run_command(FAYIN_BINARY, {"eval", "--db", db, "--speaker", "default", "--model", "lstm"});
  EXPECT_EQ(model.exit_code, 2);
  EXPECT_EQ(model.err, "fayin: --model: model 'lstm' is not one of paper, cm, fitted\n");
}

TEST(EmaCli, HaskinsFittedReportsItsSplit) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = scratch("haskins.db").string();
  std::filesystem::remove(db);
  auto imported = run_command(FAYIN_BINARY, {"import", "--db", db, "--speaker", "f01", "--manifest", manifest("haskins-f01.json"),
                                             (shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat").string()});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("phone targets (arpabet)"), std::string::npos);
  auto eval = run_command(FAYIN_BINARY, {"eval", "--db", db, "--speaker", "f01", "--model", "fitted", "--format", "json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("\"held_out\": \"2-fold over alternate label segments"), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("\"L4.x\""), std::string::npos);  // Haskins ML = left corner
}

}  // namespace
}  // namespace fayin::testing
