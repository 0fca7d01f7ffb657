// fayin legibility (render/legibility.hpp): the zī / zhī row of its table shows the tongue's apex moving and the
// palate contacts differing by the issue's measures, the nǐ / lǐ row the velum moving; a malformed --pair exits 2
// with one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "render_fixture.hpp"
#include "support/paths.hpp"
#include "support/run_command.hpp"

namespace fayin::render {
namespace {

using fayin::testing::CommandOutput;
using fayin::testing::run_command;

CommandOutput legibility(std::vector<std::string> args) {
  args.insert(args.begin(), "legibility");
  for (const char* a : {"--db", "", "--timing", "table"}) args.emplace_back(a);
  args[args.size() - 3] = render::testing::test_db_path();
  return run_command(::fayin::testing::fayin_binary(), args);
}

// The table's cells of the row that starts with `pair`, trimmed.
std::vector<std::string> row_of(const std::string& table, const std::string& pair) {
  std::istringstream in(table);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| " + pair + " |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream cols(line.substr(1));
    for (std::string c; std::getline(cols, c, '|');) {
      c.erase(0, c.find_first_not_of(' '));
      c.erase(c.find_last_not_of(' ') + 1);
      cells.push_back(c);
    }
    return cells;
  }
  return {};
}

TEST(Legibility, ZiAndZhiDifferByTheIssuesMeasuresInTheMidView) {
  FAYIN_REQUIRE_EGL();
  const CommandOutput r = legibility({"--pair", "zī/zhī", "--pair", "nǐ/lǐ"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::cout << r.out;
  EXPECT_NE(r.err.find("legibility: 2/2 nǐ / lǐ"), std::string::npos) << "progress on stderr: " << r.err;
  const std::vector<std::string> zi = row_of(r.out, "zī / zhī");
  ASSERT_EQ(zi.size(), 15u) << r.out;
  EXPECT_EQ(zi[1], "z / zh");
  EXPECT_EQ(zi[2], "tongue tip (apex)");
  EXPECT_GE(std::stod(zi[3]), 10.0) << "mm";
  EXPECT_GE(std::stod(zi[4]), 15.0) << "px in the mid view";
  EXPECT_EQ(zi[7], zi[3]) << "the apex is the articulator: its mm";
  EXPECT_GE(std::stod(zi[8]), 15.0) << "the apex's px in the mid view";
  EXPECT_GE(std::stod(zi[14]), 6.0) << "electrodes differing";
  EXPECT_NE(zi[12], zi[13]) << "the EPG patterns";
  // n and l put the apex at one place on the ridge; the velum, lowered for n only, is what moves most.
  const std::vector<std::string> ni = row_of(r.out, "nǐ / lǐ");
  ASSERT_EQ(ni.size(), 15u) << r.out;
  EXPECT_EQ(ni[2], "velum (uvula)");
  EXPECT_GE(std::stod(ni[4]), 15.0) << "the uvula's px in the mid view";
  EXPECT_NE(r.out.find("estimated targets"), std::string::npos);
}

TEST(Legibility, AMalformedPairExitsTwoWithOneLine) {
  const CommandOutput r = legibility({"--pair", "zhī"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--pair: 'zhī'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fayin::render
