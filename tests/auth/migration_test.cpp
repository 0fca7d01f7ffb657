// Migration 004 on a store written by the previous fayin (schema 003), and the constraints and cascades it adds.
#include <gtest/gtest.h>

#include "auth_fixture.hpp"
#include "store/migrations.hpp"

namespace fayin::auth {
namespace {

TEST_F(AuthTest, StoreAtVersionThreeMigratesToFourKeepingItsData) {
  const auto file = dir_ / "old.db";
  {
    auto old = store::Database::open(file);
    ASSERT_TRUE(old.has_value());
    const auto migrations = schema_migrations();
    ASSERT_GE(migrations.size(), 4u);
    ASSERT_EQ(migrations[3].name, "004_accounts.sql");
    auto applied = store::migrate(*old, migrations.first(3));
    ASSERT_TRUE(applied.has_value()) << applied.error().message;
    EXPECT_EQ(*store::schema_version(*old), 3);
    ASSERT_TRUE(old->exec("INSERT INTO speakers (id, name, provenance) VALUES ('fsew0', 'MOCHA fsew0', 'recording')").has_value());
    EXPECT_FALSE(old->exec("SELECT count(*) FROM users").has_value()) << "no accounts before 004";
  }
  auto db = store::open_store(file);
  ASSERT_TRUE(db.has_value()) << db.error().message;
  // The newest migration's number: the numbers may have gaps (012 was written before 011).
  EXPECT_EQ(*store::schema_version(*db), std::stoi(std::string(schema_migrations().back().name.substr(0, 3))));
  auto kept = db->prepare("SELECT name FROM speakers WHERE id = 'fsew0'");
  ASSERT_TRUE(*kept->step());
  EXPECT_EQ(kept->text(0), "MOCHA fsew0");
  for (const char* table : {"users", "sessions", "login_failures", "child_codes", "audit_log"}) {
    auto stmt = db->prepare(std::string("SELECT strict FROM pragma_table_list WHERE name = '") + table + "'");
    ASSERT_TRUE(stmt.has_value());
    ASSERT_TRUE(*stmt->step()) << table;
    EXPECT_EQ(stmt->integer(0), 1) << table << " is STRICT";
  }
  FailureLimiter failures;
  Accounts accounts(*db, &failures);
  EXPECT_TRUE(accounts.add_user("ms.li", Role::teacher, kGoodPassword, kT0).has_value());
  EXPECT_TRUE(accounts.login("ms.li", kGoodPassword, "10.0.0.1", kT0).has_value());
}

TEST_F(AuthTest, SchemaRefusesRowsOutsideItsRules) {
  EXPECT_FALSE(db().exec("INSERT INTO users (name, role, created_s) VALUES ('kid', 'parent', 0)").has_value());
  EXPECT_FALSE(db().exec("INSERT INTO users (name, role, created_s) VALUES ('Kid', 'child', 0)").has_value());
  EXPECT_FALSE(db().exec("INSERT INTO users (name, role, created_s) VALUES ('ms.li', 'teacher', 0)").has_value())
      << "staff need a password hash";
  EXPECT_FALSE(db().exec("INSERT INTO sessions (token_hash, user_id, created_s, last_seen_s, idle_expires_s, absolute_expires_s)"
                         " VALUES ('short', 1, 0, 0, 1, 2)")
                   .has_value());
  EXPECT_EQ(count("SELECT count(*) FROM users"), 0);
}

TEST_F(AuthTest, SessionsAndCodesDieWithTheirUser) {
  const User t = teacher();
  const User c = child();
  ASSERT_TRUE(accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0).has_value());
  auto code = accounts().issue_child_code(c.id, t.id, kT0);
  ASSERT_TRUE(code.has_value());
  ASSERT_TRUE(accounts().redeem_child_code(code->code, "10.0.0.2", kT0).has_value());
  ASSERT_TRUE(db().exec("DELETE FROM users WHERE id = " + std::to_string(t.id)).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM sessions WHERE user_id = " + std::to_string(t.id)), 0);
  EXPECT_EQ(count("SELECT coalesce(issued_by_user_id, 0) FROM child_codes"), 0) << "the code stays, its issuer is gone";
  ASSERT_TRUE(db().exec("DELETE FROM users WHERE id = " + std::to_string(c.id)).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM sessions"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM child_codes"), 0);
}

}  // namespace
}  // namespace fayin::auth
