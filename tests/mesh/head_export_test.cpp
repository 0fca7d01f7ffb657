// fayin head export as a user runs it.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mesh/glb_validator.hpp"
#include "support/read_file.hpp"
#include "support/run_command.hpp"

namespace fayin {
namespace {

TEST(HeadExport, WritesAValidGlbTwiceTheSame) {
  const auto dir = std::filesystem::temp_directory_path() / ("fayin_head_export_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto a = testing::run_command(::fayin::testing::fayin_binary(), {"head", "export", "--out", (dir / "a.glb").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b =
      testing::run_command(::fayin::testing::fayin_binary(), {"head", "export", "--out", (dir / "b.glb").string(), "--head", "default"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string bytes = testing::read_file(dir / "a.glb");
  EXPECT_EQ(bytes, testing::read_file(dir / "b.glb"));
  EXPECT_TRUE(testing::validate_glb(bytes).problems.empty());
  const auto bad =
      testing::run_command(::fayin::testing::fayin_binary(), {"head", "export", "--out", (dir / "c.glb").string(), "--head", "nobody"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--head"), std::string::npos);
  const std::filesystem::path assets = std::filesystem::path(::fayin::testing::shared_dir()) / "assets" / "makehuman";
  if (std::filesystem::exists(assets)) {
    const auto mh = testing::run_command(::fayin::testing::fayin_binary(), {"head", "export", "--out", (dir / "mh.glb").string(), "--head",
                                                                            "makehuman", "--assets", assets.string()});
    EXPECT_EQ(mh.exit_code, 0) << mh.err;
    EXPECT_NE(mh.out.find("residual"), std::string::npos);
    EXPECT_TRUE(testing::validate_glb(testing::read_file(dir / "mh.glb")).problems.empty());
  }
  std::filesystem::remove_all(dir);
}

TEST(HeadExport, RejectsBadArgumentsBeforeAnyWork) {
  const auto dir = std::filesystem::temp_directory_path() / ("fayin_head_export_args_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  struct Case {
    std::vector<std::string> args;
    std::string expected;  // a fragment of the one-line message
  };
  const std::vector<Case> cases = {
      {{"--out", dir.string()}, "--out: " + dir.string() + ": is a directory"},
      {{"--out", (dir / "missing" / "a.glb").string()}, "does not exist"},
      {{"--out", (dir / "a.glb").string(), "--manifest", (dir / "m.json").string(), "--head", "makehuman"}, "--manifest and --head"},
      {{"--out", (dir / "a.glb").string(), "--head", "makehuman", "--assets", (dir / "no_assets").string()}, "--assets: "},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"head", "export"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = testing::run_command(::fayin::testing::fayin_binary(), args);
    EXPECT_EQ(r.exit_code, 2) << c.expected;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "a.glb"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fayin
