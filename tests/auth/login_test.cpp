// Sign-in with a password: success, the same answer and cost for wrong and unknown names, disabled users,
// and the per-account and per-address rate limits on a fake clock, whose refusals cost no argon2.
#include <gtest/gtest.h>
#include <sodium.h>

#include <algorithm>
#include <chrono>

#include "auth/password.hpp"
#include "auth_fixture.hpp"

namespace fayin::auth {
namespace {

double seconds_of(auto&& fn) {
  const auto start = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST_F(AuthTest, RightPasswordOpensAStaffSession) {
  const User t = teacher();
  auto s = accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(s->token.size(), 43u);
  EXPECT_EQ(s->session.user.id, t.id);
  EXPECT_EQ(s->session.created_s, kT0);
  EXPECT_EQ(s->session.idle_expires_s, kT0 + 30 * 60);
  EXPECT_EQ(s->session.absolute_expires_s, kT0 + 12 * 60 * 60);
  auto found = accounts().session(s->token, kT0 + 1);
  ASSERT_TRUE(found.has_value() && found->has_value());
  EXPECT_EQ((*found)->id, s->session.id);
  EXPECT_EQ((*found)->user.name, "ms.li");
  EXPECT_EQ(count("SELECT count(*) FROM sessions WHERE address = '10.0.0.1'"), 1);
}

TEST_F(AuthTest, NameCaseFromATabletKeyboardIsIgnored) {
  teacher();
  EXPECT_TRUE(accounts().login("Ms.Li", kGoodPassword, "10.0.0.1", kT0).has_value());
}

TEST_F(AuthTest, WrongPasswordIsRefusedAndRecordedWithTheAddress) {
  teacher();
  auto s = accounts().login("ms.li", "not the password", "10.0.0.9", kT0);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().kind, AuthError::Kind::bad_credentials);
  EXPECT_EQ(s.error().message, "login: wrong user name or password");
  EXPECT_EQ(account_failures("ms.li", kT0), 1);
  EXPECT_EQ(address_failures("10.0.0.9", kT0), 1);
  EXPECT_EQ(count("SELECT count(*) FROM login_failures"), 0) << "counted in memory, not written";
  EXPECT_EQ(count("SELECT count(*) FROM sessions"), 0);
}

TEST_F(AuthTest, UnknownUserGetsTheSameAnswerAndIsCountedToo) {
  teacher();
  auto unknown = accounts().login("mr.wang", kGoodPassword, "10.0.0.9", kT0);
  auto wrong = accounts().login("ms.li", "not the password", "10.0.0.9", kT0);
  ASSERT_FALSE(unknown.has_value());
  ASSERT_FALSE(wrong.has_value());
  EXPECT_EQ(unknown.error().kind, wrong.error().kind);
  EXPECT_EQ(unknown.error().message, wrong.error().message);
  EXPECT_EQ(account_failures("mr.wang", kT0), 1);
  auto impossible = accounts().login("no such name!", kGoodPassword, "10.0.0.9", kT0);
  ASSERT_FALSE(impossible.has_value());
  EXPECT_EQ(impossible.error().message, wrong.error().message);
}

TEST_F(AuthTest, UnknownUserCostsTheSameArgon2TimeAsAKnownOne) {
  teacher();
  (void)accounts().login("warm.up", "not the password", "10.0.0.1", kT0);  // makes the dummy hash once
  double known = 1e9, unknown = 1e9;
  for (int i = 0; i < 3; ++i) {
    known = std::min(known, seconds_of([&] { (void)accounts().login("ms.li", "not the password", "10.0.0.2", kT0); }));
    unknown = std::min(unknown, seconds_of([&] { (void)accounts().login("mr.wang", "not the password", "10.0.0.3", kT0); }));
  }
  // Both run one argon2id verification (~0.05-0.2 s); without the dummy hash the unknown name took microseconds.
  EXPECT_GT(known, 0.01);
  EXPECT_GT(unknown, 0.5 * known) << "known " << known << " s, unknown " << unknown << " s";
  EXPECT_LT(unknown, 2.0 * known) << "known " << known << " s, unknown " << unknown << " s";
}

TEST_F(AuthTest, DisabledUserCannotSignInEvenWithTheRightPassword) {
  const User t = teacher();
  ASSERT_TRUE(accounts().set_disabled(t.id, true).has_value());
  auto s = accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().kind, AuthError::Kind::bad_credentials);
  EXPECT_EQ(s.error().message, "login: user 'ms.li' is disabled");
  EXPECT_EQ(count("SELECT count(*) FROM sessions"), 0);
}

TEST_F(AuthTest, ChildCannotSignInWithAPassword) {
  child("kid");
  auto s = accounts().login("kid", "", "10.0.0.1", kT0);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().kind, AuthError::Kind::bad_credentials);
}

TEST_F(AuthTest, FiveFailuresLockTheAccountEvenForTheRightPasswordUntilTheWindowSlides) {
  teacher();
  teacher("mr.wang");
  for (int i = 0; i < kMaxFailuresPerAccount; ++i) {
    auto s = accounts().login("ms.li", "not the password", "10.0.0." + std::to_string(i), kT0 + i * 60);
    ASSERT_EQ(s.error().kind, AuthError::Kind::bad_credentials) << "attempt " << i;
  }
  const std::int64_t now = kT0 + 5 * 60;
  auto locked = accounts().login("ms.li", kGoodPassword, "10.0.0.99", now);
  ASSERT_FALSE(locked.has_value());
  EXPECT_EQ(locked.error().kind, AuthError::Kind::rate_limited);
  // The first failure (at kT0) leaves the window at kT0 + 15 min.
  EXPECT_EQ(locked.error().retry_after_s, kT0 + kFailureWindow_s - now);
  EXPECT_EQ(locked.error().message, "login: too many failed sign-ins for user 'ms.li'; try again in 600 s");
  EXPECT_EQ(account_failures("ms.li", now), 5) << "a refused attempt is not counted";
  EXPECT_TRUE(accounts().login("mr.wang", kGoodPassword, "10.0.0.99", now).has_value()) << "other accounts are not locked";

  EXPECT_EQ(accounts().login("ms.li", kGoodPassword, "10.0.0.99", kT0 + kFailureWindow_s - 1).error().kind, AuthError::Kind::rate_limited);
  auto open = accounts().login("ms.li", kGoodPassword, "10.0.0.99", kT0 + kFailureWindow_s);
  ASSERT_TRUE(open.has_value()) << open.error().message;
  EXPECT_EQ(account_failures("ms.li", kT0 + kFailureWindow_s), 0) << "success clears the failures";
}

TEST_F(AuthTest, SuccessClearsTheAccountsFailures) {
  teacher();
  for (int i = 0; i < kMaxFailuresPerAccount - 1; ++i) (void)accounts().login("ms.li", "not the password", "10.0.0.1", kT0);
  ASSERT_TRUE(accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0 + 1).has_value());
  for (int i = 0; i < kMaxFailuresPerAccount - 1; ++i)
    EXPECT_EQ(accounts().login("ms.li", "not the password", "10.0.0.1", kT0 + 2).error().kind, AuthError::Kind::bad_credentials);
  EXPECT_TRUE(accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0 + 3).has_value());
}

TEST_F(AuthTest, TwentyFailuresFromOneAddressLockTheAddress) {
  for (std::string_view name : {"ms.li", "mr.wang", "ms.zhao", "mr.chen", "ms.sun", "mr.zhou"}) teacher(name);
  // 4 guesses at each of 5 names: no account reaches its limit, the address does.
  int made = 0;
  for (std::string_view name : {"ms.li", "mr.wang", "ms.zhao", "mr.chen", "ms.sun"})
    for (int i = 0; i < 4; ++i, ++made)
      ASSERT_EQ(accounts().login(name, "not the password", "203.0.113.7", kT0 + made).error().kind, AuthError::Kind::bad_credentials);
  ASSERT_EQ(made, kMaxFailuresPerAddress);
  auto locked = accounts().login("mr.zhou", kGoodPassword, "203.0.113.7", kT0 + 30);
  ASSERT_FALSE(locked.has_value());
  EXPECT_EQ(locked.error().kind, AuthError::Kind::rate_limited);
  EXPECT_EQ(locked.error().retry_after_s, kFailureWindow_s - 30);
  EXPECT_NE(locked.error().message.find("from this address"), std::string::npos) << locked.error().message;
  EXPECT_TRUE(accounts().login("mr.zhou", kGoodPassword, "198.51.100.1", kT0 + 30).has_value()) << "another address";
  EXPECT_TRUE(accounts().login("mr.zhou", kGoodPassword, "203.0.113.7", kT0 + kFailureWindow_s).has_value())
      << "the first failure left the window";
}

TEST_F(AuthTest, RefusalWhileRateLimitedRunsNoArgon2) {
  teacher();
  for (int i = 0; i < kMaxFailuresPerAccount; ++i) (void)accounts().login("ms.li", "not the password", "10.0.0.1", kT0);
  const double one_wrong = seconds_of([&] { (void)accounts().login("mr.wang", "not the password", "10.0.0.2", kT0); });
  constexpr int kRefusals = 20;
  const double refusals = seconds_of([&] {
    for (int i = 0; i < kRefusals; ++i)
      ASSERT_EQ(accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0 + 1).error().kind, AuthError::Kind::rate_limited);
  });
  // 20 refusals together take less than one argon2 verification: each is a few indexed queries.
  EXPECT_LT(refusals, one_wrong) << kRefusals << " refusals " << refusals << " s, one wrong password " << one_wrong << " s";
}

TEST_F(AuthTest, SignInRehashesWhenTheParametersChanged) {
  const User t = teacher();
  ASSERT_EQ(sodium_init() >= 0, true);
  char old_hash[crypto_pwhash_STRBYTES];
  ASSERT_EQ(crypto_pwhash_str_alg(old_hash, kGoodPassword.data(), kGoodPassword.size(), crypto_pwhash_OPSLIMIT_INTERACTIVE + 1,
                                  crypto_pwhash_MEMLIMIT_INTERACTIVE / 2, crypto_pwhash_ALG_ARGON2ID13),
            0);
  auto update = db().prepare("UPDATE users SET password_hash = ?1 WHERE id = ?2");
  ASSERT_TRUE(update->bind(1, std::string_view(old_hash)).bind(2, t.id).run().has_value());
  ASSERT_TRUE(needs_rehash(old_hash));
  ASSERT_TRUE(accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0).has_value());
  auto stmt = db().prepare("SELECT password_hash FROM users WHERE id = ?1");
  ASSERT_TRUE(*stmt->bind(1, t.id).step());
  const std::string now_stored = stmt->text(0);
  EXPECT_NE(now_stored, old_hash);
  EXPECT_FALSE(needs_rehash(now_stored)) << now_stored;
  EXPECT_TRUE(verify_password(now_stored, kGoodPassword));
}

}  // namespace
}  // namespace fayin::auth
