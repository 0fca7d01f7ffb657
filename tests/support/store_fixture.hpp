#pragma once
// A fresh migrated store (<dir>/fayin.db) per test in a TempDirTest directory, with the SQL helpers the store
// tests share: one integer a query counts, and a staff user inserted directly (argon2 would cost 0.1 s and
// 64 MiB each and is tested in tests/auth). Header-only: the test links fayin_store.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "store/database.hpp"
#include "store/default_speaker.hpp"
#include "support/temp_dir.hpp"

namespace fayin::testing {

// An arbitrary fixed "now" (2024-03-01T00:00:00Z) for the fake clocks of the store tests.
inline constexpr std::int64_t kT0 = 1'709'251'200;

class StoreFixture : public TempDirTest {
 protected:
  // A derived fixture calls this first and returns when HasFatalFailure() (the store did not open).
  void SetUp() override {
    TempDirTest::SetUp();
    auto db = store::open_store(path());
    ASSERT_TRUE(db.has_value()) << db.error().message;
    db_.emplace(std::move(*db));
  }
  // A derived fixture resets what it built over db() first, then calls this.
  void TearDown() override {
    db_.reset();
    TempDirTest::TearDown();
  }
  std::filesystem::path path() const { return dir_ / "fayin.db"; }
  store::Database& db() { return *db_; }

  // The integer in the first column of the first row of sql; -1 (and a failure recorded) when there is none.
  std::int64_t count(const std::string& sql) {
    auto stmt = db().prepare(sql);
    EXPECT_TRUE(stmt.has_value()) << sql;
    if (!stmt) return -1;
    auto row = stmt->step();
    EXPECT_TRUE(row.has_value() && *row) << sql;
    return stmt->integer(0);
  }

  // A staff user with a stand-in password hash (the schema wants one; nobody signs in with it): its id.
  std::int64_t insert_staff(std::string_view name, std::string_view role, bool disabled) {
    auto stmt = db().prepare("INSERT INTO users (name, role, password_hash, disabled, created_s) VALUES (?1, ?2, ?3, ?4, ?5) RETURNING id");
    EXPECT_TRUE(stmt.has_value());
    stmt->bind(1, name).bind(2, role).bind(3, std::string_view("$argon2id$not-a-real-hash")).bind(4, disabled ? 1 : 0);
    auto row = stmt->bind(5, kT0).step();
    EXPECT_TRUE(row.has_value() && *row) << name;
    const std::int64_t id = stmt->integer(0);
    EXPECT_TRUE(stmt->run().has_value());
    return id;
  }

  std::optional<store::Database> db_;
};

}  // namespace fayin::testing
