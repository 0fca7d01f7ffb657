// Child codes: readable-aloud shape without look-alikes, redeemable on several devices, revocable (which signs
// the devices out), expiring after 14 days, stored hashed, and wrong codes rate-limited per address.
#include <gtest/gtest.h>

#include <set>

#include "auth/child_code.hpp"
#include "auth/token.hpp"
#include "auth_fixture.hpp"

namespace fayin::auth {
namespace {

TEST(ChildCode, IsTwoGroupsOfFourWithoutAmbiguousCharacters) {
  std::set<std::string> seen;
  std::set<char> used;
  for (int i = 0; i < 10000; ++i) {
    const std::string code = new_child_code();
    ASSERT_EQ(code.size(), 9u) << code;
    ASSERT_EQ(code[4], '-') << code;
    for (std::size_t j = 0; j < code.size(); ++j) {
      if (j == 4) continue;
      ASSERT_EQ(std::string_view("0O1IL").find(code[j]), std::string_view::npos) << code;
      ASSERT_NE(kChildCodeAlphabet.find(code[j]), std::string_view::npos) << code;
      used.insert(code[j]);
    }
    seen.insert(code);
  }
  EXPECT_EQ(used.size(), kChildCodeAlphabet.size());
  EXPECT_EQ(kChildCodeAlphabet.size(), 31u);
  EXPECT_EQ(seen.size(), 10000u);
}

TEST(ChildCode, NormalizeAcceptsWhatAChildTypes) {
  EXPECT_EQ(normalize_child_code("K7QM-X2PD"), "K7QMX2PD");
  EXPECT_EQ(normalize_child_code("k7qm x2pd"), "K7QMX2PD");
  EXPECT_EQ(normalize_child_code(" K7QMX2PD "), "K7QMX2PD");
  EXPECT_FALSE(normalize_child_code("K7QM-X2P").has_value());
  EXPECT_FALSE(normalize_child_code("K7QM-X2PDD").has_value());
  EXPECT_FALSE(normalize_child_code("K7QM-X2P0").has_value()) << "0 is not in the alphabet";
  EXPECT_FALSE(normalize_child_code("").has_value());
}

class ChildCodeTest : public AuthTest {
 protected:
  void SetUp() override {
    AuthTest::SetUp();
    teacher_ = teacher();
    child_ = child();
  }
  NewChildCode issue(std::int64_t at_s = kT0) {
    auto code = accounts().issue_child_code(child_.id, teacher_.id, at_s);
    EXPECT_TRUE(code.has_value()) << code.error().message;
    return code.value_or(NewChildCode{});
  }
  User teacher_, child_;
};

TEST_F(ChildCodeTest, OneCodeSignsInOnTwoDevices) {
  const NewChildCode code = issue();
  EXPECT_EQ(code.info.expires_s, kT0 + 14 * 24 * 60 * 60);
  EXPECT_EQ(code.info.issued_by_user_id, teacher_.id);
  auto tablet = accounts().redeem_child_code(code.code, "10.0.0.5", kT0 + 60);
  auto phone = accounts().redeem_child_code("  " + code.code.substr(0, 4) + code.code.substr(5), "10.0.0.6", kT0 + 120);
  ASSERT_TRUE(tablet.has_value()) << tablet.error().message;
  ASSERT_TRUE(phone.has_value()) << phone.error().message;
  EXPECT_NE(tablet->token, phone->token);
  EXPECT_EQ(tablet->session.user.id, child_.id);
  EXPECT_EQ(tablet->session.user.role, Role::child);
  EXPECT_EQ(tablet->session.idle_expires_s, kT0 + 60 + kChildIdle_s);
  EXPECT_EQ(tablet->session.absolute_expires_s, kT0 + 60 + kChildAbsolute_s);
  EXPECT_TRUE(accounts().session(tablet->token, kT0 + 6 * 24 * 3600)->has_value()) << "a child's device stays signed in";
  EXPECT_TRUE(accounts().session(phone->token, kT0 + 200)->has_value());
}

TEST_F(ChildCodeTest, CodesAreStoredOnlyAsHashes) {
  const NewChildCode code = issue();
  const std::string plain = *normalize_child_code(code.code);
  EXPECT_EQ(count("SELECT count(*) FROM child_codes WHERE code_hash = '" + token_hash(plain) + "'"), 1);
  auto stmt = db().prepare("SELECT code_hash, child_user_id, issued_by_user_id, created_s, expires_s FROM child_codes");
  ASSERT_TRUE(*stmt->step());
  for (int column = 0; column < 5; ++column) {
    EXPECT_EQ(stmt->text(column).find(plain), std::string::npos);
    EXPECT_EQ(stmt->text(column).find(code.code), std::string::npos);
  }
}

TEST_F(ChildCodeTest, RevokingTheCodesSignsEveryDeviceOut) {
  const NewChildCode code = issue();
  auto tablet = accounts().redeem_child_code(code.code, "10.0.0.5", kT0);
  auto phone = accounts().redeem_child_code(code.code, "10.0.0.6", kT0);
  ASSERT_TRUE(tablet.has_value() && phone.has_value());
  auto revoked = accounts().revoke_child_codes(child_.id);
  ASSERT_TRUE(revoked.has_value());
  EXPECT_EQ(*revoked, 1);
  EXPECT_FALSE(accounts().session(tablet->token, kT0 + 1)->has_value());
  EXPECT_FALSE(accounts().session(phone->token, kT0 + 1)->has_value());
  auto again = accounts().redeem_child_code(code.code, "10.0.0.5", kT0 + 2);
  ASSERT_FALSE(again.has_value());
  EXPECT_EQ(again.error().kind, AuthError::Kind::bad_credentials);
  EXPECT_EQ(again.error().message, "child code: wrong, expired or revoked");
}

TEST_F(ChildCodeTest, CodeExpiresFourteenDaysAfterIssue) {
  const NewChildCode code = issue();
  EXPECT_TRUE(accounts().redeem_child_code(code.code, "10.0.0.5", kT0 + kChildCodeLifetime_s - 1).has_value());
  auto late = accounts().redeem_child_code(code.code, "10.0.0.5", kT0 + kChildCodeLifetime_s);
  ASSERT_FALSE(late.has_value());
  EXPECT_EQ(late.error().kind, AuthError::Kind::bad_credentials);
}

TEST_F(ChildCodeTest, WrongCodesAreRateLimitedPerAddressEvenBeforeARightOne) {
  const NewChildCode code = issue();
  for (int i = 0; i < kMaxFailuresPerAddress; ++i) {
    auto wrong = accounts().redeem_child_code(i % 2 ? new_child_code() : "nonsense", "203.0.113.7", kT0 + i);
    ASSERT_EQ(wrong.error().kind, AuthError::Kind::bad_credentials) << "attempt " << i;
  }
  auto locked = accounts().redeem_child_code(code.code, "203.0.113.7", kT0 + 60);
  ASSERT_FALSE(locked.has_value());
  EXPECT_EQ(locked.error().kind, AuthError::Kind::rate_limited);
  EXPECT_EQ(locked.error().retry_after_s, kFailureWindow_s - 60);
  EXPECT_TRUE(locked.error().message.starts_with("child code: too many failed sign-ins")) << locked.error().message;
  EXPECT_TRUE(accounts().redeem_child_code(code.code, "198.51.100.1", kT0 + 60).has_value());
  EXPECT_EQ(address_failures("203.0.113.7", kT0 + 60), kMaxFailuresPerAddress);
  EXPECT_EQ(count("SELECT count(*) FROM login_failures"), 0) << "counted in memory, not written";
}

TEST_F(ChildCodeTest, AnIpv6ClientIsCountedByItsSlash64) {
  const NewChildCode code = issue();
  // A fresh address of the same /64 for every guess: they count together.
  for (int i = 0; i < kMaxFailuresPerAddress; ++i) {
    auto wrong = accounts().redeem_child_code(new_child_code(), "2001:db8:1:2::" + std::to_string(i + 1), kT0 + i);
    ASSERT_EQ(wrong.error().kind, AuthError::Kind::bad_credentials) << "attempt " << i;
  }
  auto locked = accounts().redeem_child_code(code.code, "2001:db8:1:2:ffff:ffff:ffff:ffff", kT0 + 60);
  ASSERT_FALSE(locked.has_value());
  EXPECT_EQ(locked.error().kind, AuthError::Kind::rate_limited);
  EXPECT_EQ(address_failures("2001:db8:1:2::/64", kT0 + 60), kMaxFailuresPerAddress);
  EXPECT_TRUE(accounts().redeem_child_code(code.code, "2001:db8:1:3::1", kT0 + 60).has_value()) << "another /64";
}

TEST_F(ChildCodeTest, AGlobalBudgetOfFailuresStopsGuessesFromManyAddresses) {
  const NewChildCode code = issue();
  // One failure from each of kMaxChildCodeFailuresGlobal addresses: none is over its own limit.
  for (int i = 0; i < kMaxChildCodeFailuresGlobal; ++i) {
    const std::string address = "198.18." + std::to_string(i / 250) + "." + std::to_string(i % 250 + 1);
    auto wrong = accounts().redeem_child_code(new_child_code(), address, kT0 + i);
    ASSERT_EQ(wrong.error().kind, AuthError::Kind::bad_credentials) << "attempt " << i;
  }
  auto locked = accounts().redeem_child_code(code.code, "192.0.2.99", kT0 + kMaxChildCodeFailuresGlobal);
  ASSERT_FALSE(locked.has_value());
  EXPECT_EQ(locked.error().kind, AuthError::Kind::rate_limited);
  EXPECT_TRUE(locked.error().message.starts_with("child code: too many failed sign-ins on this server")) << locked.error().message;
  EXPECT_EQ(locked.error().retry_after_s, kFailureWindow_s - kMaxChildCodeFailuresGlobal);
  // Once the oldest failure leaves the window, a code works again.
  EXPECT_TRUE(accounts().redeem_child_code(code.code, "192.0.2.99", kT0 + kFailureWindow_s).has_value());
}

// Issue 23: a flood from one address is counted in memory: no row per attempt, one report (an audit entry, written
// by the server) per address and window with every wrong and refused attempt counted, and the lockout as before.
TEST_F(ChildCodeTest, FiveHundredWrongCodesFromOneAddressMakeOneReportAndNoRows) {
  const NewChildCode code = issue();
  for (int i = 0; i < 500; ++i) {
    auto wrong = accounts().redeem_child_code(new_child_code(), "203.0.113.7", kT0 + i);
    ASSERT_FALSE(wrong.has_value());
    ASSERT_EQ(wrong.error().kind, i < kMaxFailuresPerAddress ? AuthError::Kind::bad_credentials : AuthError::Kind::rate_limited) << i;
  }
  EXPECT_EQ(count("SELECT count(*) FROM login_failures"), 0);
  EXPECT_TRUE(failures().take_reports(kT0 + kFailureWindow_s - 1).empty()) << "the window is still open";
  // The first counted failure (at kT0) leaves the window at kT0 + kFailureWindow_s: until then the address is locked.
  EXPECT_EQ(accounts().redeem_child_code(code.code, "203.0.113.7", kT0 + kFailureWindow_s - 1).error().kind, AuthError::Kind::rate_limited);
  const std::vector<FailureReport> reports = failures().take_reports(kT0 + kFailureWindow_s);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].address, "203.0.113.7");
  EXPECT_EQ(reports[0].kind, FailureKind::child_code);
  EXPECT_EQ(reports[0].first_s, kT0);
  EXPECT_EQ(reports[0].count, 501) << "500 attempts and the refused right code";
  EXPECT_TRUE(failures().take_reports(kT0 + 10 * kFailureWindow_s).empty()) << "taken once";
  EXPECT_TRUE(accounts().redeem_child_code(code.code, "203.0.113.7", kT0 + kFailureWindow_s + kMaxFailuresPerAddress).has_value());
}

TEST_F(ChildCodeTest, SavedFailuresKeepTheLockoutAcrossARestart) {
  const NewChildCode code = issue();
  for (int i = 0; i < kMaxFailuresPerAddress; ++i) (void)accounts().redeem_child_code(new_child_code(), "203.0.113.7", kT0 + i);
  for (int i = 0; i < kMaxFailuresPerAccount; ++i) (void)accounts().login("ms.li", "not the password", "10.0.0.1", kT0 + i);
  auto saved = accounts().save_failures(failures(), kT0 + 60);
  ASSERT_TRUE(saved.has_value()) << saved.error().message;
  EXPECT_EQ(count("SELECT count(*) FROM login_failures"), *saved);

  FailureLimiter restarted;  // the next process's
  Accounts after(db(), &restarted);
  auto loaded = after.load_failures(restarted, kT0 + 120);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  EXPECT_EQ(*loaded, *saved);
  EXPECT_EQ(count("SELECT count(*) FROM login_failures"), 0);
  EXPECT_EQ(after.redeem_child_code(code.code, "203.0.113.7", kT0 + 120).error().kind, AuthError::Kind::rate_limited);
  EXPECT_EQ(after.login("ms.li", kGoodPassword, "10.0.0.2", kT0 + 120).error().kind, AuthError::Kind::rate_limited);
  EXPECT_TRUE(after.redeem_child_code(code.code, "198.51.100.1", kT0 + 120).has_value()) << "another address";
  EXPECT_TRUE(after.redeem_child_code(code.code, "203.0.113.7", kT0 + kFailureWindow_s + kMaxFailuresPerAddress).has_value());
}

TEST_F(ChildCodeTest, FailedRoomJoinsSpendTheGlobalBudgetOfCodes) {
  const NewChildCode code = issue();
  for (int i = 0; i < kMaxChildCodeFailuresGlobal; ++i) {
    const std::string address = "198.18." + std::to_string(i / 250) + "." + std::to_string(i % 250 + 1);
    ASSERT_TRUE(accounts().check_invite_rate(address, kT0 + i).has_value()) << i;
    ASSERT_TRUE(accounts().record_invite_failure(address, kT0 + i).has_value()) << i;
  }
  auto join = accounts().check_invite_rate("192.0.2.99", kT0 + kMaxChildCodeFailuresGlobal);
  ASSERT_FALSE(join.has_value());
  EXPECT_EQ(join.error().kind, AuthError::Kind::rate_limited);
  EXPECT_TRUE(join.error().message.starts_with("room invite: too many failed sign-ins on this server")) << join.error().message;
  auto redeemed = accounts().redeem_child_code(code.code, "192.0.2.100", kT0 + kMaxChildCodeFailuresGlobal);
  ASSERT_FALSE(redeemed.has_value());
  EXPECT_EQ(redeemed.error().kind, AuthError::Kind::rate_limited);
  EXPECT_TRUE(accounts().redeem_child_code(code.code, "192.0.2.100", kT0 + kFailureWindow_s).has_value());
}

TEST_F(ChildCodeTest, WithoutALimiterSignInsAreRefusedNotUnlimited) {
  const NewChildCode code = issue();
  Accounts bare(db());
  auto redeemed = bare.redeem_child_code(code.code, "10.0.0.5", kT0);
  ASSERT_FALSE(redeemed.has_value());
  EXPECT_EQ(redeemed.error().kind, AuthError::Kind::failure);
  EXPECT_EQ(bare.login("ms.li", kGoodPassword, "10.0.0.5", kT0).error().kind, AuthError::Kind::failure);
}

TEST_F(ChildCodeTest, OnlyAnEnabledChildGetsCodesFromAStaffUser) {
  auto for_teacher = accounts().issue_child_code(teacher_.id, teacher_.id, kT0);
  ASSERT_FALSE(for_teacher.has_value());
  EXPECT_EQ(for_teacher.error().kind, AuthError::Kind::bad_input);
  EXPECT_EQ(for_teacher.error().message, "user 'ms.li' is not a child");
  EXPECT_EQ(accounts().issue_child_code(child_.id, child_.id, kT0).error().kind, AuthError::Kind::bad_input);
  EXPECT_EQ(accounts().issue_child_code(999, teacher_.id, kT0).error().kind, AuthError::Kind::not_found);
  auto by_system = accounts().issue_child_code(child_.id, 0, kT0);
  ASSERT_TRUE(by_system.has_value());
  EXPECT_EQ(by_system->info.issued_by_user_id, 0);

  const NewChildCode code = issue();
  ASSERT_TRUE(accounts().set_disabled(child_.id, true).has_value());
  EXPECT_EQ(accounts().redeem_child_code(code.code, "10.0.0.5", kT0).error().kind, AuthError::Kind::bad_credentials);
  EXPECT_EQ(accounts().issue_child_code(child_.id, teacher_.id, kT0).error().kind, AuthError::Kind::bad_input);
}

TEST_F(ChildCodeTest, ListShowsWhenAndByWhomNeverTheCode) {
  const NewChildCode first = issue(kT0);
  const NewChildCode second = issue(kT0 + 100);
  auto listed = accounts().list_child_codes(child_.id);
  ASSERT_TRUE(listed.has_value());
  ASSERT_EQ(listed->size(), 2u);
  EXPECT_EQ((*listed)[0].id, second.info.id) << "newest first";
  EXPECT_EQ((*listed)[0].created_s, kT0 + 100);
  EXPECT_EQ((*listed)[0].expires_s, kT0 + 100 + kChildCodeLifetime_s);
  EXPECT_EQ((*listed)[1].issued_by_user_id, teacher_.id);
  EXPECT_EQ((*listed)[1].child_user_id, child_.id);
  EXPECT_NE(first.code, second.code);
}

}  // namespace
}  // namespace fayin::auth
