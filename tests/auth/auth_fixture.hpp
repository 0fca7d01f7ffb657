#pragma once
// A fresh migrated store in a temporary directory per test, with Accounts and AuditLog over it and a fake
// clock (the tests pass times, Accounts never reads the system clock).
#include <gtest/gtest.h>

#include <optional>
#include <string_view>

#include "auth/accounts.hpp"
#include "auth/audit.hpp"
#include "support/store_fixture.hpp"

namespace fayin::auth {

using testing::kT0;  // the fake clock's start
inline constexpr std::string_view kGoodPassword = "correct horse battery";

class AuthTest : public testing::StoreFixture {
 protected:
  void SetUp() override {
    StoreFixture::SetUp();
    if (HasFatalFailure()) return;
    accounts_.emplace(db(), &failures_);
    audit_.emplace(db());
  }
  void TearDown() override {
    audit_.reset();
    accounts_.reset();
    StoreFixture::TearDown();
  }
  Accounts& accounts() { return *accounts_; }
  FailureLimiter& failures() { return failures_; }
  // How many failures the limiter holds at now_s for a name, or for an address (their most recent, up to the limit).
  int account_failures(std::string_view account, std::int64_t now_s) const {
    int n = 0;
    for (const StoredFailure& f : failures_.snapshot(now_s)) n += f.account && *f.account == account ? 1 : 0;
    return n;
  }
  int address_failures(std::string_view address, std::int64_t now_s) const {
    int n = 0;
    for (const StoredFailure& f : failures_.snapshot(now_s)) n += !f.account && f.address == address ? 1 : 0;
    return n;
  }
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

  FailureLimiter failures_;
  std::optional<Accounts> accounts_;
  std::optional<AuditLog> audit_;
};

}  // namespace fayin::auth
