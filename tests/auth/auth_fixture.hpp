#pragma once
// A fresh migrated store in a temporary directory per test, with Accounts and AuditLog over it and a fake
// clock (the tests pass times, Accounts never reads the system clock).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "auth/accounts.hpp"
#include "auth/audit.hpp"
#include "store/default_speaker.hpp"

namespace fayin::auth {

// An arbitrary fixed start (2024-03-01T00:00:00Z) for the fake clock.
inline constexpr std::int64_t kT0 = 1'709'251'200;
inline constexpr std::string_view kGoodPassword = "correct horse battery";

class AuthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("fayin_auth_test_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    auto db = store::open_store(path());
    ASSERT_TRUE(db.has_value()) << db.error().message;
    db_.emplace(std::move(*db));
    accounts_.emplace(*db_);
    audit_.emplace(*db_);
  }
  void TearDown() override {
    audit_.reset();
    accounts_.reset();
    db_.reset();
    std::filesystem::remove_all(dir_);
  }
  std::filesystem::path path() const { return dir_ / "fayin.db"; }
  store::Database& db() { return *db_; }
  Accounts& accounts() { return *accounts_; }
  AuditLog& audit() { return *audit_; }

  User teacher(std::string_view name = "ms.li") {
    auto u = accounts().add_user(name, Role::teacher, kGoodPassword, kT0);
    EXPECT_TRUE(u.has_value()) << u.error().message;
    return u.value_or(User{});
  }
  User child(std::string_view name = "child-17") {
    auto u = accounts().add_child_user(name, kT0);
    EXPECT_TRUE(u.has_value()) << u.error().message;
    return u.value_or(User{});
  }
  std::int64_t count(const std::string& sql) {
    auto stmt = db().prepare(sql);
    EXPECT_TRUE(stmt.has_value());
    auto row = stmt->step();
    EXPECT_TRUE(row.has_value() && *row);
    return stmt->integer(0);
  }

  std::filesystem::path dir_;
  std::optional<store::Database> db_;
  std::optional<Accounts> accounts_;
  std::optional<AuditLog> audit_;
};

}  // namespace fayin::auth
