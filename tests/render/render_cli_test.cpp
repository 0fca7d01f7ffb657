// fayin render: writes a PNG that libpng reads back, exits 2 with one line for bad input and 1 when rendering
// is off (FAYIN_RENDER=off), as DESIGN §8 says.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/label_font.hpp"
#include "render/png.hpp"
#include "render/sheet.hpp"
#include "render_fixture.hpp"
#include "support/run_command.hpp"

namespace fayin::render {
namespace {

namespace fs = std::filesystem;
using fayin::testing::CommandOutput;
using fayin::testing::run_command;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CommandOutput fayin(std::vector<std::string> args) {
  args.push_back("--db");
  args.push_back(render::testing::test_db_path());
  args.push_back("--timing");
  args.push_back("table");
  return run_command(::fayin::testing::fayin_binary(), args);
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("fayin_render_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RenderCli, WritesAPngOfTheAskedSize) {
  FAYIN_REQUIRE_EGL();
  const fs::path out = dir_ / "zi.png";
  const CommandOutput r =
      fayin({"render", "zi1", "--t", "0.1", "--view", "side", "--width", "320", "--height", "240", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("side view of 'zi1'"), std::string::npos) << r.out;
  auto image = decode_png(read_file(out));
  ASSERT_TRUE(image) << image.error();
  EXPECT_EQ(image->width, 320);
  EXPECT_EQ(image->height, 240);
  EXPECT_GT(render::testing::count_foreground(*image), 320 * 240 / 5);

  const fs::path sheet = dir_ / "sheet.png";
  const CommandOutput s = fayin({"render", "zi1", "--sheet", "--out", sheet.string()});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  auto sheet_image = decode_png(read_file(sheet));
  ASSERT_TRUE(sheet_image) << sheet_image.error();
  // zi: two segments (z, i), so two columns, each a label above the mid view.
  EXPECT_EQ(sheet_image->width, kSheetGutterPx + 2 * (kSheetCellWidth + kSheetGutterPx));
  EXPECT_EQ(sheet_image->height, kSheetGutterPx + kSheetLabelHeight + kSheetCellHeight + kSheetGutterPx);
}

TEST_F(RenderCli, DrawsTheMidViewAndSheetsOfTheViewsAsked) {
  FAYIN_REQUIRE_EGL();
  const fs::path out = dir_ / "mid.png";
  const CommandOutput r = fayin({"render", "zhi1", "--t", "0.1", "--view", "mid", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mid view of 'zhi1'"), std::string::npos) << r.out;
  auto image = decode_png(read_file(out));
  ASSERT_TRUE(image) << image.error();
  EXPECT_EQ(image->width, 640);
  EXPECT_EQ(image->height, 480);
  EXPECT_GT(render::testing::count_foreground(*image), 640 * 480 / 5);

  const fs::path sheet = dir_ / "mid-front.png";
  const CommandOutput s = fayin({"render", "zhi1", "--sheet", "--sheet-views", "mid,front", "--out", sheet.string()});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("mid,front"), std::string::npos) << s.out;
  auto sheet_image = decode_png(read_file(sheet));
  ASSERT_TRUE(sheet_image) << sheet_image.error();
  EXPECT_EQ(sheet_image->height, kSheetGutterPx + kSheetLabelHeight + 2 * (kSheetCellHeight + kSheetGutterPx));
}

TEST_F(RenderCli, WithoutTheLabelFontTheSheetIsDrawnUnlabelledWithOneWarning) {
  FAYIN_REQUIRE_EGL();
  const fs::path out = dir_ / "unlabelled.png";
  ::setenv(kLabelFontVariable, "/nonexistent/font.ttc", 1);
  const CommandOutput r = fayin({"render", "zi1", "--sheet", "--out", out.string()});
  ::unsetenv(kLabelFontVariable);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int warnings = 0;
  std::istringstream lines_of(r.err);
  for (std::string line; std::getline(lines_of, line);) warnings += line.find("label") != std::string::npos ? 1 : 0;
  EXPECT_EQ(warnings, 1) << r.err;
  EXPECT_NE(r.err.find("fayin: warning: sheet drawn without labels: no label font: /nonexistent/font.ttc"), std::string::npos) << r.err;
  auto image = decode_png(read_file(out));
  ASSERT_TRUE(image) << image.error();
  // The strips are there, empty.
  int ink = 0;
  for (int y = kSheetGutterPx; y < kSheetGutterPx + kSheetLabelHeight; ++y)
    for (int x = kSheetGutterPx; x < kSheetGutterPx + kSheetCellWidth; ++x)
      ink += std::equal(kSheetLabelRgba.begin(), kSheetLabelRgba.end(), image->rgba.begin() + long(image->offset(x, y))) ? 0 : 1;
  EXPECT_EQ(ink, 0);
}

TEST_F(RenderCli, BadInputExitsTwoWithOneLineNamingIt) {
  const std::string out = (dir_ / "x.png").string();
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  std::vector<Case> cases = {
      {{"render", "zi1", "--t", "0.1", "--view", "top", "--out", out}, "--view: 'top' is not one of front, side, mid, both"},
      {{"render", "zi1", "--t", "0.1", "--view", "Mid", "--out", out}, "--view: 'Mid'"},
      {{"render", "zi1", "--sheet", "--sheet-views", "top", "--out", out}, "--sheet-views: 'top' is not one of front, side, mid"},
      {{"render", "zi1", "--sheet", "--sheet-views", "both", "--out", out}, "--sheet-views: 'both'"},
      {{"render", "zi1", "--sheet", "--sheet-views", "mid,mid", "--out", out}, "--sheet-views: 'mid' is listed twice"},
      {{"render", "zi1", "--t", "0.1", "--width", "4000", "--out", out}, "--width: 4000"},
      {{"render", "zi1", "--out", out}, "--t: required"},
      {{"render", "zi1", "--t", "0.1", "--out", (dir_ / "no" / "such" / "x.png").string()}, "--out: "},
      {{"render", "zi1", "--t", "0.1", "--out", dir_.string()}, "is a directory"},
      {{"render", "zi1", "--t", "nan", "--out", out}, "--t: nan is not a time"},
      {{"render", "zi1", "--t", "-0.5", "--out", out}, "--t: -0.5 is not a time"},
      {{"render", "zi1", "--t", "0.1x", "--out", out}, "--t"},
  };
  if (render::testing::renderer() != nullptr)  // needs the clip's duration, so a renderer must exist
    cases.push_back({{"render", "zi1", "--t", "99", "--out", out}, "--t: 99 s is outside clip"});
  for (const Case& c : cases) {
    const CommandOutput r = fayin(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.names << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.names;
  }
}

TEST_F(RenderCli, RenderingSwitchedOffExitsOne) {
  const fs::path out = dir_ / "off.png";
  ::setenv(kRenderSwitchVariable, "off", 1);
  const CommandOutput r = fayin({"render", "zi1", "--t", "0.1", "--out", out.string()});
  ::unsetenv(kRenderSwitchVariable);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("rendering off: FAYIN_RENDER=off"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderHelp, TheHelpNamesTheRenderCommandAndItsOptions) {
  const CommandOutput top = run_command(::fayin::testing::fayin_binary(), {"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("render"), std::string::npos);
  const CommandOutput help = run_command(::fayin::testing::fayin_binary(), {"render", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* option : {"--t", "--view", "mid", "--out", "--width", "--height", "--sheet", "--sheet-views", "--speaker", "--model",
                             "--db", "FAYIN_RENDER=off", "FAYIN_LABEL_FONT"})
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace fayin::render
