// Sessions on a fake clock: idle and absolute expiry, the once-a-minute touch, revocation, purging, and
// tokens that exist only as hashes in the store.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "auth/token.hpp"
#include "auth_fixture.hpp"
#include "support/read_file.hpp"

namespace fayin::auth {
namespace {

class SessionTest : public AuthTest {
 protected:
  NewSession sign_in(std::int64_t at_s, std::string_view address = "10.0.0.1") {
    auto s = accounts().login("ms.li", kGoodPassword, address, at_s);
    EXPECT_TRUE(s.has_value()) << s.error().message;
    return s.value_or(NewSession{});
  }
  bool alive(const std::string& token, std::int64_t at_s) {
    auto s = accounts().session(token, at_s);
    EXPECT_TRUE(s.has_value()) << s.error().message;
    return s.has_value() && s->has_value();
  }
  std::int64_t last_seen(std::int64_t session_id) {
    return count("SELECT last_seen_s FROM sessions WHERE id = " + std::to_string(session_id));
  }
  void SetUp() override {
    AuthTest::SetUp();
    teacher();
  }
};

TEST_F(SessionTest, UnusedSessionExpiresAfterTheIdleTimeAndIsDeleted) {
  const NewSession s = sign_in(kT0);
  EXPECT_EQ(count("SELECT count(*) FROM sessions"), 1);
  EXPECT_FALSE(alive(s.token, kT0 + kStaffIdle_s));
  EXPECT_EQ(count("SELECT count(*) FROM sessions"), 0) << "an expired session found is deleted";
}

TEST_F(SessionTest, UseExtendsTheIdleTimeButNeverPastTheAbsoluteLimit) {
  const NewSession s = sign_in(kT0);
  std::int64_t t = kT0;
  for (; t < kT0 + kStaffAbsolute_s - 20 * 60; t += 20 * 60) ASSERT_TRUE(alive(s.token, t)) << t - kT0 << " s";
  ASSERT_TRUE(alive(s.token, kT0 + kStaffAbsolute_s - 15 * 60));
  auto late = accounts().session(s.token, kT0 + kStaffAbsolute_s - 1);
  ASSERT_TRUE(late.has_value() && late->has_value());
  EXPECT_EQ((*late)->idle_expires_s, kT0 + kStaffAbsolute_s) << "capped at the absolute expiry";
  EXPECT_FALSE(alive(s.token, kT0 + kStaffAbsolute_s)) << "12 h after sign-in, however busy";
}

TEST_F(SessionTest, LastSeenIsWrittenAtMostOnceAMinute) {
  const NewSession s = sign_in(kT0);
  ASSERT_TRUE(alive(s.token, kT0 + 30));
  EXPECT_EQ(last_seen(s.session.id), kT0) << "30 s later: no write";
  ASSERT_TRUE(alive(s.token, kT0 + kTouchInterval_s - 1));
  EXPECT_EQ(last_seen(s.session.id), kT0);
  auto touched = accounts().session(s.token, kT0 + kTouchInterval_s);
  ASSERT_TRUE(touched.has_value() && touched->has_value());
  EXPECT_EQ(last_seen(s.session.id), kT0 + kTouchInterval_s);
  EXPECT_EQ((*touched)->last_seen_s, kT0 + kTouchInterval_s);
  EXPECT_EQ((*touched)->idle_expires_s, kT0 + kTouchInterval_s + kStaffIdle_s);
  ASSERT_TRUE(alive(s.token, kT0 + kTouchInterval_s + 59));
  EXPECT_EQ(last_seen(s.session.id), kT0 + kTouchInterval_s);
}

TEST_F(SessionTest, RevokeEndsOneSessionRevokeAllEndsEvery) {
  const NewSession a = sign_in(kT0);
  const NewSession b = sign_in(kT0);
  const NewSession c = sign_in(kT0);
  auto revoked = accounts().revoke(a.token);
  ASSERT_TRUE(revoked.has_value());
  EXPECT_TRUE(*revoked);
  EXPECT_FALSE(*accounts().revoke(a.token)) << "already gone";
  EXPECT_FALSE(alive(a.token, kT0 + 1));
  EXPECT_TRUE(alive(b.token, kT0 + 1));
  auto all = accounts().revoke_all(b.session.user.id);
  ASSERT_TRUE(all.has_value());
  EXPECT_EQ(*all, 2);
  EXPECT_FALSE(alive(b.token, kT0 + 2));
  EXPECT_FALSE(alive(c.token, kT0 + 2));
}

TEST_F(SessionTest, UnknownAndMalformedTokensAreNoSession) {
  sign_in(kT0);
  EXPECT_FALSE(alive(new_token(), kT0));
  EXPECT_FALSE(alive("", kT0));
  EXPECT_FALSE(alive(std::string(1000, 'a'), kT0));
}

TEST_F(SessionTest, TokensExistInTheStoreOnlyAsHashes) {
  std::vector<NewSession> sessions;
  for (int i = 0; i < 5; ++i) sessions.push_back(sign_in(kT0 + i));
  auto stmt = db().prepare("SELECT token_hash, user_id, created_s, last_seen_s, address FROM sessions");
  ASSERT_TRUE(stmt.has_value());
  int rows = 0;
  while (*stmt->step()) {
    ++rows;
    for (int column = 0; column < 5; ++column)
      for (const NewSession& s : sessions) EXPECT_EQ(stmt->text(column).find(s.token), std::string::npos);
  }
  EXPECT_EQ(rows, 5);
  for (const NewSession& s : sessions)
    EXPECT_EQ(count("SELECT count(*) FROM sessions WHERE token_hash = '" + token_hash(s.token) + "'"), 1);
  // Nor anywhere in the files: the database and its write-ahead log.
  const std::string bytes = ::fayin::testing::read_file(path()) + ::fayin::testing::read_file(path().string() + "-wal");
  ASSERT_NE(bytes.find(token_hash(sessions[0].token)), std::string::npos) << "the scan reads the stored rows";
  for (const NewSession& s : sessions) EXPECT_EQ(bytes.find(s.token), std::string::npos);
}

TEST_F(SessionTest, PurgeDeletesOnlyWhatHasExpired) {
  const NewSession old_one = sign_in(kT0);          // idle end at 30 min
  const NewSession fresh = sign_in(kT0 + 20 * 60);  // idle end at 50 min
  // Failures a shutdown left for the next start (Accounts::save_failures), one of them already out of the window.
  for (const std::int64_t at_s : {kT0 + 10 * 60, kT0 + 20 * 60})
    ASSERT_TRUE(db().exec("INSERT INTO login_failures (kind, account, address, at_s) VALUES ('password', 'mr.nobody', '', " +
                          std::to_string(at_s) + ")")
                    .has_value());
  ASSERT_EQ(count("SELECT count(*) FROM login_failures"), 2);
  const std::int64_t now = kT0 + 30 * 60;  // the old session's idle end; the 10-min failure left the window
  auto purged = accounts().purge_expired(now);
  ASSERT_TRUE(purged.has_value());
  EXPECT_EQ(*purged, 1 + 1);
  EXPECT_EQ(count("SELECT count(*) FROM sessions"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM login_failures"), 1);
  EXPECT_TRUE(alive(fresh.token, now));
  EXPECT_FALSE(alive(old_one.token, kT0 + 1)) << "purged, not just expired";
}

}  // namespace
}  // namespace fayin::auth
