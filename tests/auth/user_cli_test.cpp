// `fayin user` as an operator runs it: real processes on a real store; exit 0, 2 for bad input, 1 for a
// failure of the machine; errors are one line on stderr.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include <algorithm>
#include <filesystem>
#include <regex>

#include "auth/accounts.hpp"
#include "store/default_speaker.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace fayin::auth {
namespace {

using fayin::testing::CommandOutput;
using fayin::testing::run_command;

class UserCliTest : public ::fayin::testing::TempDirTest {
 protected:
  CommandOutput fayin(std::vector<std::string> args) { return run_command(::fayin::testing::fayin_binary(), args, dir_.string()); }
  // Runs fayin with stdin_line on its standard input (through sh, since run_command gives /dev/null).
  CommandOutput fayin_with_stdin(const std::string& stdin_line, const std::string& args) {
    return run_command("/bin/sh",
                       {"-c", "printf '%s\\n' '" + stdin_line + "' | '" + std::string(::fayin::testing::fayin_binary()) + "' " + args},
                       dir_.string());
  }
  std::string db() const { return (dir_ / "test.db").string(); }
};

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

void expect_one_line_error(const CommandOutput& r, int exit_code, const std::string& contains) {
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_TRUE(r.err.starts_with("fayin: ")) << r.err;
  EXPECT_NE(r.err.find(contains), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(UserCliTest, AddPrintsAOneTimePasswordThatSignsInAndMustBeChanged) {
  const auto r = fayin({"user", "add", "--role", "teacher", "ms.li", "--db", db()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_match(r.out, m, std::regex("user ms\\.li \\(teacher\\) created; one-time password: ([2-9A-HJKMNP-Za-hjkmnp-z]{20})\n")))
      << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  auto store = store::open_store(db());
  ASSERT_TRUE(store.has_value());
  FailureLimiter failures;
  Accounts accounts(*store, &failures);
  auto s = accounts.login("ms.li", m[1].str(), "127.0.0.1", 1'709'251'200);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_TRUE(s->session.user.must_change_password);
  auto audited = store->prepare(
      "SELECT count(*) FROM audit_log WHERE actor_user_id = 0 AND action = 'create' AND object_kind = 'user' AND object_id = ?1");
  ASSERT_TRUE(*audited->bind(1, s->session.user.id).step());
  EXPECT_EQ(audited->integer(0), 1);
}

TEST_F(UserCliTest, PasswordFromStandardInput) {
  const auto r = fayin_with_stdin("a long enough secret", "user add --role rater mr.wang --password-stdin --db '" + db() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "user mr.wang (rater) created\n");
  auto store = store::open_store(db());
  FailureLimiter failures;
  Accounts accounts(*store, &failures);
  auto s = accounts.login("mr.wang", "a long enough secret", "127.0.0.1", 1'709'251'200);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_FALSE(s->session.user.must_change_password);
}

TEST_F(UserCliTest, ShortPasswordFromStandardInputIsBadInput) {
  const auto r = fayin_with_stdin("123456789", "user add --role teacher ms.li --password-stdin --db '" + db() + "'");
  expect_one_line_error(r, 2, "password: 9 characters, at least 12 are required");
  const auto none = fayin({"user", "add", "--role", "teacher", "ms.li", "--password-stdin", "--db", db()});
  expect_one_line_error(none, 2, "--password-stdin");
}

TEST_F(UserCliTest, BadRoleNameAndDuplicateAreBadInput) {
  expect_one_line_error(fayin({"user", "add", "--role", "parent", "ms.li", "--db", db()}), 2, "--role: 'parent'");
  expect_one_line_error(fayin({"user", "add", "--role", "child", "kid", "--db", db()}), 2, "--role: 'child'");
  expect_one_line_error(fayin({"user", "add", "--role", "teacher", "Ms.Li", "--db", db()}), 2, "user name 'Ms.Li'");
  expect_one_line_error(fayin({"user", "add", "ms.li", "--db", db()}), 2, "--role");
  ASSERT_EQ(fayin({"user", "add", "--role", "teacher", "ms.li", "--db", db()}).exit_code, 0);
  expect_one_line_error(fayin({"user", "add", "--role", "admin", "ms.li", "--db", db()}), 2, "user 'ms.li' already exists");
}

TEST_F(UserCliTest, UnopenableStoreIsAFailureOfTheMachine) {
  expect_one_line_error(fayin({"user", "add", "--role", "teacher", "ms.li", "--db", (dir_ / "no/such/dir/x.db").string()}), 1,
                        "no/such/dir");
  expect_one_line_error(fayin({"user", "list", "--db", (dir_ / "no/such/dir/x.db").string()}), 1, "no/such/dir");
}

TEST_F(UserCliTest, ListPrintsIdNameRoleDisabled) {
  ASSERT_EQ(fayin({"user", "add", "--role", "teacher", "ms.li", "--db", db()}).exit_code, 0);
  ASSERT_EQ(fayin({"user", "add", "--role", "admin", "root", "--db", db()}).exit_code, 0);
  const auto r = fayin({"user", "list", "--db", db()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "id\tname\trole\tdisabled\n1\tms.li\tteacher\tno\n2\troot\tadmin\tno\n");
}

TEST_F(UserCliTest, FirstAdminPrintsItsPasswordOnlyTheFirstTime) {
  const auto first = fayin({"user", "first-admin", "--db", db()});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_TRUE(std::regex_match(first.out, std::regex("first admin: admin; one-time password: [2-9A-Za-z]{20} \\(shown once; "
                                                     "change it after signing in\\)\n")))
      << first.out;
  const auto second = fayin({"user", "first-admin", "--db", db()});
  EXPECT_EQ(second.exit_code, 0) << second.err;
  EXPECT_TRUE(second.out.empty()) << second.out;
  EXPECT_TRUE(second.err.empty()) << second.err;
  const auto list = fayin({"user", "list", "--db", db()});
  EXPECT_EQ(list.out, "id\tname\trole\tdisabled\n1\tadmin\tadmin\tno\n");
}

TEST_F(UserCliTest, HelpDescribesTheSubcommands) {
  const auto r = fayin({"user", "--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* word : {"add", "list", "first-admin", "--role admin|teacher|rater NAME", "--password-stdin"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << " in\n" << r.out;
  const auto add = fayin({"user", "add", "--help"});
  EXPECT_EQ(add.exit_code, 0) << add.err;
  for (const char* word : {"--role", "--db", "--password-stdin", "at least 12 characters"})
    EXPECT_NE(add.out.find(word), std::string::npos) << word << " in\n" << add.out;
  const auto top = fayin({"--help"});
  EXPECT_NE(top.out.find("user"), std::string::npos) << top.out;
  EXPECT_EQ(fayin({"user"}).exit_code, 2) << "a subcommand is required";
}

}  // namespace
}  // namespace fayin::auth
