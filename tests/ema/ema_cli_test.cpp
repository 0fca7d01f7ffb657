// fayin import and fayin eval on the real data sets: exit codes, one-line errors, Table-1 output, plots.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "ema_fixture.hpp"
#include "support/run_command.hpp"

namespace fayin::testing {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("fayin_ema_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::string manifest(const std::string& name) { return std::string(::fayin::testing::source_dir()) + "/data/manifests/" + name; }

// A store's path in the scratch directory, with no store there yet.
std::string fresh_db(const std::string& name) {
  const std::filesystem::path db = scratch(name);
  std::filesystem::remove(db);
  return db.string();
}

// `fayin import --db db --speaker speaker --manifest <the project's manifest_name> files...`.
CommandOutput import_files(const std::string& db, const std::string& speaker, const std::string& manifest_name,
                           const std::vector<std::string>& files) {
  std::vector<std::string> args = {"import", "--db", db, "--speaker", speaker, "--manifest", manifest(manifest_name)};
  args.insert(args.end(), files.begin(), files.end());
  return run_command(::fayin::testing::fayin_binary(), args);
}

TEST(EmaCli, ImportAndEvalMocha) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = fresh_db("mocha.db");
  const std::string file = (shared_ema() / "mocha-timit-fsew0" / "fsew0_001.ema").string();
  auto imported = import_files(db, "fsew0", "mocha-fsew0.json", {file});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.err.find("import: [########################] 1/1 fsew0_001.ema: 966 frames"), std::string::npos) << imported.err;
  EXPECT_NE(imported.out.find("not recorded (zero displacement, excluded from RMS): right_lip_corner, left_lip_corner"), std::string::npos);
  auto again = import_files(db, "fsew0", "mocha-fsew0.json", {file});
  ASSERT_EQ(again.exit_code, 0) << again.err;

  const std::string plot = scratch("fig3.svg").string();
  auto eval = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "fsew0", "--model", "cm", "--plot", plot});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("not comparable with the paper's Mandarin Table 1"), std::string::npos);
  EXPECT_NE(eval.out.find("fsew0_001"), std::string::npos);
  EXPECT_NE(eval.out.find("T1.x"), std::string::npos);
  EXPECT_EQ(eval.out.find("L1.x"), std::string::npos);  // MOCHA has no lip corners
  const std::string svg = read_file(plot);
  EXPECT_EQ(svg.rfind("<svg xmlns=", 0), 0u);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);

  auto csv =
      run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "fsew0", "--model", "paper", "--format", "csv"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("utterance,model,protocol,sensor,label,axis,rms_mm,frames\n", 0), 0u);
  EXPECT_NE(csv.out.find("fsew0_001,paper,held-out,tongue_tip,T1,x,"), std::string::npos);
  auto in_sample = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "fsew0", "--model", "paper",
                                                                  "--protocol", "in-sample", "--format", "csv"});
  ASSERT_EQ(in_sample.exit_code, 0) << in_sample.err;
  EXPECT_NE(in_sample.out.find("fsew0_001,paper,in-sample,tongue_tip,T1,x,"), std::string::npos);
}

TEST(EmaCli, BadInputsExitTwoWithOneLine) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = scratch("bad.db").string();
  const std::string truncated = scratch("cut.pos").string();
  {
    std::string bytes = read_file(shared_ema() / "artk-format-fixtures" / "ag500.pos");
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, 1000);
  }
  auto bad = run_command(::fayin::testing::fayin_binary(), {"import", "--db", db, "--speaker", "x", truncated});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "fayin: ema: cut.pos: byte 672: truncated frame 2 (expected 336 bytes of 12 channels x 7 float32, 328 left)\n");
  auto missing =
      run_command(::fayin::testing::fayin_binary(), {"import", "--db", db, "--speaker", "x", "--manifest", "/nonexistent.json", truncated});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "fayin: --manifest: ema: /nonexistent.json: cannot open\n");
  auto def = run_command(::fayin::testing::fayin_binary(), {"import", "--db", db, "--speaker", "default", truncated});
  EXPECT_EQ(def.exit_code, 2);
  auto none = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "default"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err, "fayin: --speaker: speaker 'default' has no recordings (fayin import first)\n");
  // One bad value per eval option: exit status 2 and the line naming the option and its choices.
  const struct {
    std::string option, value, err;
  } bad_options[] = {
      {"--model", "lstm", "fayin: --model: model 'lstm' is not one of paper, cm, fitted\n"},
      {"--eq1-scope", "axis", "fayin: --eq1-scope: 'axis' is not one of phoneme, sensor\n"},
      {"--protocol", "all", "fayin: --protocol: 'all' is not one of held-out, in-sample\n"},
      {"--reference", "oracle", "fayin: --reference: 'oracle' is not one of none, rest, own-key-poses\n"},
      {"--split", "random", "fayin: --split: 'random' is not one of by-phone, alternate\n"},
  };
  for (const auto& o : bad_options) {
    SCOPED_TRACE(o.option);
    auto r = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "default", o.option, o.value});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, o.err);
  }
}

TEST(EmaCli, HaskinsFittedReportsItsSplit) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = fresh_db("haskins.db");
  auto imported = import_files(db, "f01", "haskins-f01.json", {(shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat").string()});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("phone targets (arpabet)"), std::string::npos);
  EXPECT_NE(imported.out.find("critical sensors: 17 of 17 phones from data/phone_sets/arpabet.tsv\n"), std::string::npos) << imported.out;
  auto eval =
      run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "f01", "--model", "fitted", "--format", "json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("\"protocol\": \"held-out\""), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("\"split\": \"2-fold by phone"), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("\"segment_split\": \"by-phone\""), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("\"speech_rms_mm\": "), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("dominance and targets fitted on the training frames only"), std::string::npos);
  EXPECT_NE(eval.out.find("\"unscored\": ["), std::string::npos);
  auto refused = run_command(::fayin::testing::fayin_binary(),
                             {"eval", "--db", db, "--speaker", "f01", "--model", "fitted", "--protocol", "in-sample"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.err, "fayin: --protocol: fitted is scored held-out only (its parameters are learned)\n");
  EXPECT_NE(eval.out.find("\"L4.x\""), std::string::npos);  // Haskins ML = left corner
  auto rest =
      run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "f01", "--reference", "rest", "--format", "csv"});
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_NE(rest.out.find("F01_B01_S01_R01_N,rest (reference),held-out,all,all,xz,"), std::string::npos) << rest.out;
  auto own_fitted = run_command(::fayin::testing::fayin_binary(),
                                {"eval", "--db", db, "--speaker", "f01", "--model", "fitted", "--reference", "own-key-poses"});
  EXPECT_EQ(own_fitted.exit_code, 2);
  EXPECT_EQ(own_fitted.err, "fayin: --reference: own-key-poses is for paper and cm (fitted solves its own targets)\n");
  auto own_in_sample = run_command(::fayin::testing::fayin_binary(),
                                   {"eval", "--db", db, "--speaker", "f01", "--reference", "own-key-poses", "--protocol", "in-sample"});
  EXPECT_EQ(own_in_sample.exit_code, 2);
  EXPECT_EQ(own_in_sample.err, "fayin: --reference: a reference is scored held-out only\n");
}

TEST(EmaCli, EvalChecksThePlotPathBeforeEvaluatingAndNamesThePhoneSet) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = fresh_db("plot.db");
  auto imported = import_files(db, "gr", "ag501-greek.json", {(shared_ema() / "ag501-greek" / "0021.pos").string()});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("critical sensors: no table for phone set greek-words (data/phone_sets/): dominance 1 on every sensor\n"),
            std::string::npos)
      << imported.out;
  auto png = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "gr", "--plot", scratch("fig.png").string()});
  EXPECT_EQ(png.exit_code, 2);
  EXPECT_EQ(png.err, "fayin: --plot: only .svg is written (got '" + scratch("fig.png").string() + "')\n");
  EXPECT_TRUE(png.out.empty()) << png.out;  // refused before evaluating
  const std::string missing_dir = scratch("no_such_dir").string();
  auto missing = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "gr", "--plot", missing_dir + "/fig.svg"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "fayin: --plot: directory " + missing_dir + " does not exist\n");
  EXPECT_TRUE(missing.out.empty()) << missing.out;
  auto text = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "gr"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("these recordings are not Mandarin (phone set greek-words)"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("English"), std::string::npos) << text.out;
}

TEST(EmaCli, EvalTableWidensToTheLongestUtteranceName) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = fresh_db("wide.db");
  const std::filesystem::path dir = scratch("wide");
  std::filesystem::create_directories(dir);
  const std::string stem = "an_utterance_name_longer_than_sixteen";
  std::ofstream(dir / (stem + ".pos"), std::ios::binary) << read_file(shared_ema() / "ag501-greek" / "0021.pos");
  std::ofstream(dir / (stem + "-tags.txt"), std::ios::binary) << read_file(shared_ema() / "ag501-greek" / "0021-tags.txt");
  auto imported = import_files(db, "w", "ag501-greek.json", {(dir / (stem + ".pos")).string()});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  auto text = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", "w"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  // The name and its RMS are separated by at least one space, as in every other row.
  EXPECT_NE(text.out.find(stem + "   "), std::string::npos) << text.out;
  const std::size_t header = text.out.find("utterance");
  const std::size_t row = text.out.find(stem);
  ASSERT_NE(header, std::string::npos);
  const std::size_t header_rms = text.out.find("RMS", header) - header;
  const std::size_t row_end = text.out.find_first_not_of(' ', row + stem.size());
  const std::size_t row_number_end = text.out.find(' ', row_end);
  EXPECT_EQ(row_number_end - row, header_rms + 3);  // right-aligned under "RMS"
}

TEST(EmaCli, FittedPlotShowsTheFoldThatPredictedTheRecording) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = fresh_db("folds.db");
  const std::filesystem::path dir = scratch("folds");
  std::filesystem::create_directories(dir);
  const std::string mat = read_file(shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat");
  std::ofstream(dir / "a.mat", std::ios::binary) << mat;
  std::ofstream(dir / "b.mat", std::ios::binary) << mat;
  auto imported = import_files(db, "f01", "haskins-f01.json", {(dir / "a.mat").string(), (dir / "b.mat").string()});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  const std::string plot = (dir / "b.svg").string();
  auto eval = run_command(::fayin::testing::fayin_binary(),
                          {"eval", "--db", db, "--speaker", "f01", "--model", "fitted", "--utterance", "b", "--plot", plot});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("leave-one-recording-out"), std::string::npos) << eval.out;
  const std::string svg = read_file(plot);
  EXPECT_NE(svg.find("dominance of fold 2 shown"), std::string::npos);  // b is recording 2, predicted by fold 2
}

// Writes text into the scratch directory and returns its path.
std::string write_scratch(const std::string& name, const std::string& bytes) {
  const std::string path = scratch(name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string first_lines(const std::string& text, std::size_t lines) {
  std::size_t at = 0;
  for (std::size_t i = 0; i < lines && at != std::string::npos; ++i) at = text.find('\n', at) + 1;
  return text.substr(0, at);
}

// fayin import must either store every file or nothing: after a failure the speaker has no recordings.
void expect_nothing_imported(const std::string& db, const std::string& speaker) {
  auto none = run_command(::fayin::testing::fayin_binary(), {"eval", "--db", db, "--speaker", speaker});
  EXPECT_EQ(none.exit_code, 2) << none.out;
}

TEST(EmaCli, RecordingCutAtLineBoundaryExitsTwoNamingTheLabelLine) {
  FAYIN_REQUIRE_SHARED_EMA();
  const auto dir = shared_ema() / "mocha-timit-fsew0";
  const std::string db = fresh_db("cut_mocha.db");
  const std::filesystem::path cut_dir = scratch("cut_mocha");
  std::filesystem::create_directories(cut_dir);
  const std::string ema = (cut_dir / "fsew0_001.ema").string();
  std::ofstream(ema, std::ios::binary) << first_lines(read_file(dir / "fsew0_001.ema"), 400);  // `head -n 400`
  std::ofstream(cut_dir / "fsew0_001.lab", std::ios::binary) << read_file(dir / "fsew0_001.lab");
  auto cut = import_files(db, "cut", "mocha-fsew0.json", {ema});
  EXPECT_EQ(cut.exit_code, 2);
  // 400 frames at 500 Hz end at 0.798 s; line 10 "0.75 0.92 ii" is the first speech label past them.
  EXPECT_EQ(cut.err,
            "fayin: ema: fsew0_001.lab: line 10: speech segment \"ii\" [0.75, 0.92] s runs past the data, which end at "
            "0.798 s (400 frames; the recording is cut short)\n");
  expect_nothing_imported(db, "cut");
  // The whole file (labels' trailing silence runs 0.27 s past the data) still imports.
  std::ofstream(ema, std::ios::binary) << read_file(dir / "fsew0_001.ema");
  auto whole = import_files(db, "cut", "mocha-fsew0.json", {ema});
  EXPECT_EQ(whole.exit_code, 0) << whole.err;
}

TEST(EmaCli, NonFiniteCoordinateExitsTwoNamingLineOrByte) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = fresh_db("nan.db");
  {  // MOCHA ascii: tt_x is column 5 of 20 (token 7 of the row); line 10 = frame 9.
    const auto dir = shared_ema() / "mocha-timit-fsew0";
    const std::filesystem::path nan_dir = scratch("nan_mocha");
    std::filesystem::create_directories(nan_dir);
    std::string text = read_file(dir / "fsew0_001.ema");
    std::size_t at = 0;
    for (int i = 0; i < 9; ++i) at = text.find('\n', at) + 1;
    std::size_t token = at;
    for (int t = 0; t < 6; ++t) token = text.find_first_not_of(" \t", text.find_first_of(" \t", token));
    const std::size_t token_end = text.find_first_of(" \t\n", token);
    text.replace(token, token_end - token, "nan");
    std::ofstream(nan_dir / "fsew0_001.ema", std::ios::binary) << text;
    std::ofstream(nan_dir / "fsew0_001.lab", std::ios::binary) << read_file(dir / "fsew0_001.lab");
    auto r = import_files(db, "nan", "mocha-fsew0.json", {(nan_dir / "fsew0_001.ema").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "fayin: ema: fsew0_001.ema: line 10: frame 9 channel tt: expected a finite number\n");
  }
  {  // AG501 binary: socket 5 (tongue_tip) x of frame 7 sits at 402 + 7 * 448 + 4 * 28 = byte 3650.
    const auto dir = shared_ema() / "ag501-greek";
    const std::filesystem::path inf_dir = scratch("inf_ag501");
    std::filesystem::create_directories(inf_dir);
    std::string bytes = read_file(dir / "0021.pos");
    const auto inf = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::infinity());
    std::memcpy(bytes.data() + 3650, &inf, 4);  // little-endian host, as the file
    std::ofstream(inf_dir / "0021.pos", std::ios::binary) << bytes;
    std::ofstream(inf_dir / "0021-tags.txt", std::ios::binary) << read_file(dir / "0021-tags.txt");
    auto r = import_files(db, "nan", "ag501-greek.json", {(inf_dir / "0021.pos").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "fayin: ema: 0021.pos: byte 3650: frame 7 channel 5: expected a finite number\n");
  }
  expect_nothing_imported(db, "nan");
}

TEST(EmaCli, DirectoryAsInputOrManifestExitsTwo) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = scratch("dir.db").string();
  const std::string dir = scratch("a_directory").string();
  std::filesystem::create_directories(dir);
  auto as_file = run_command(::fayin::testing::fayin_binary(), {"import", "--db", db, "--speaker", "x", dir});
  EXPECT_EQ(as_file.exit_code, 2);
  EXPECT_EQ(as_file.err, "fayin: ema: " + dir + ": not a regular file (expected a file, got a directory or device)\n");
  auto as_manifest = run_command(::fayin::testing::fayin_binary(), {"import", "--db", db, "--speaker", "x", "--manifest", dir,
                                                                    (shared_ema() / "artk-format-fixtures" / "ag500.pos").string()});
  EXPECT_EQ(as_manifest.exit_code, 2);
  EXPECT_EQ(as_manifest.err, "fayin: --manifest: ema: " + dir + ": not a regular file (expected a file, got a directory or device)\n");
}

TEST(EmaCli, AFileThatSaysWhatItIsReadAsAnotherFormatNamesTheManifestToPass) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = fresh_db("recognise.db");
  const std::string mat = (shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat").string();
  auto no_manifest = run_command(::fayin::testing::fayin_binary(), {"import", "--db", db, "--speaker", "f01", mat});
  EXPECT_EQ(no_manifest.exit_code, 2);
  EXPECT_EQ(no_manifest.err,
            "fayin: ema: F01_B01_S01_R01_N.mat: byte 0: this is a MATLAB MAT file (format \"mview-mat\"), not ag500-pos: pass a "
            "manifest with \"format\": \"mview-mat\", e.g. --manifest data/manifests/haskins-f01.json\n");
  const std::string mocha = (shared_ema() / "mocha-timit-fsew0" / "fsew0_001.ema").string();
  auto mocha_no_manifest = run_command(::fayin::testing::fayin_binary(), {"import", "--db", db, "--speaker", "fsew0", mocha});
  EXPECT_EQ(mocha_no_manifest.exit_code, 2);
  EXPECT_EQ(mocha_no_manifest.err,
            "fayin: ema: fsew0_001.ema: byte 0: this is text in columns of numbers (MOCHA's ASCII EMA) (format \"mocha-ascii\"), "
            "not ag500-pos: pass a manifest with \"format\": \"mocha-ascii\", e.g. --manifest data/manifests/mocha-fsew0.json\n");
  const std::string ag501 = (shared_ema() / "ag501-greek" / "0021.pos").string();
  auto as_mocha = import_files(db, "g", "mocha-fsew0.json", {ag501});
  EXPECT_EQ(as_mocha.exit_code, 2);
  EXPECT_EQ(as_mocha.err,
            "fayin: ema: 0021.pos: byte 0: this is an AG501 .pos file (format \"ag501-pos\"), not mocha-ascii: pass a manifest "
            "with \"format\": \"ag501-pos\", e.g. --manifest data/manifests/ag501-greek.json\n");
  const std::string est = (shared_ema() / "artk-format-fixtures" / "esttrack.bin").string();
  auto est_as_mat = import_files(db, "e", "haskins-f01.json", {est});
  EXPECT_EQ(est_as_mat.exit_code, 2);
  EXPECT_EQ(est_as_mat.err,
            "fayin: ema: esttrack.bin: byte 0: this is an EST track (format \"est\"), not mview-mat: pass a manifest with "
            "\"format\": \"est\"\n");
  expect_nothing_imported(db, "f01");
  expect_nothing_imported(db, "fsew0");
  expect_nothing_imported(db, "g");
}

TEST(EmaCli, TruncatedMatFileExitsTwoNamingTheElement) {
  FAYIN_REQUIRE_SHARED_EMA();
  const std::string db = fresh_db("cut_mat.db");
  const std::string whole = read_file(shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat");
  ASSERT_EQ(whole.size(), 296445u);
  // One miCOMPRESSED element at byte 128 of 8 + 296309 bytes.
  const std::string cut = write_scratch("cut.mat", whole.substr(0, 200000));
  auto r = import_files(db, "f01", "haskins-f01.json", {cut});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "fayin: ema: cut.mat: byte 128: truncated element of type 15 (expected 296309 bytes, 199864 left)\n");
  const std::string header_only = write_scratch("header.mat", whole.substr(0, 100));
  auto h = import_files(db, "f01", "haskins-f01.json", {header_only});
  EXPECT_EQ(h.exit_code, 2);
  EXPECT_EQ(h.err, "fayin: ema: header.mat: byte 0: truncated header (expected 128 bytes, file has 100)\n");
  expect_nothing_imported(db, "f01");
}

}  // namespace
}  // namespace fayin::testing
