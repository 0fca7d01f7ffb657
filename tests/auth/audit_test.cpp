// The audit log: appended entries are listed newest first in pages; the store refuses to change or delete
// them (triggers); actions and kinds are vocabulary words, so no content can be written as one.
#include <gtest/gtest.h>

#include "auth_fixture.hpp"

namespace fayin::auth {
namespace {

TEST_F(AuthTest, AuditEntriesAreListedNewestFirstInPages) {
  for (int i = 0; i < 5; ++i) {
    auto id = audit().append({7, "read", "child", 100 + i, "10.0.0.1"}, kT0 + i);
    ASSERT_TRUE(id.has_value()) << id.error().message;
  }
  auto page = audit().list(3);
  ASSERT_TRUE(page.has_value());
  ASSERT_EQ(page->size(), 3u);
  EXPECT_EQ((*page)[0].object_id, 104);
  EXPECT_EQ((*page)[0].at_s, kT0 + 4);
  EXPECT_EQ((*page)[0].actor_user_id, 7);
  EXPECT_EQ((*page)[0].action, "read");
  EXPECT_EQ((*page)[0].object_kind, "child");
  EXPECT_EQ((*page)[0].address, "10.0.0.1");
  auto next = audit().list(3, page->back().id);
  ASSERT_TRUE(next.has_value());
  ASSERT_EQ(next->size(), 2u);
  EXPECT_EQ((*next)[0].object_id, 101);
  EXPECT_EQ((*next)[1].object_id, 100);
  EXPECT_EQ(audit().list(0).error().kind, AuthError::Kind::bad_input);
  EXPECT_EQ(audit().list(kMaxAuditPage + 1).error().kind, AuthError::Kind::bad_input);
}

TEST_F(AuthTest, AuditEntriesAreFilteredByActorActionAndTime) {
  ASSERT_TRUE(audit().append({7, "read", "child", 1, ""}, kT0).has_value());
  ASSERT_TRUE(audit().append({8, "read", "child", 2, ""}, kT0 + 10).has_value());
  ASSERT_TRUE(audit().append({7, "login", "session", 3, ""}, kT0 + 20).has_value());
  ASSERT_TRUE(audit().append({0, "login_failed", "session", 0, ""}, kT0 + 30).has_value());
  const auto ids = [&](const AuditFilter& f) {
    std::vector<std::int64_t> out;
    const auto entries = audit().list(10, 0, f);
    for (const AuditEntry& e : entries.value()) out.push_back(e.object_id);
    return out;
  };
  using Ids = std::vector<std::int64_t>;
  EXPECT_EQ(ids({}), (Ids{0, 3, 2, 1}));
  EXPECT_EQ(ids({7, "", 0, 0}), (Ids{3, 1}));
  EXPECT_EQ(ids({0, "", 0, 0}), (Ids{0}));
  EXPECT_EQ(ids({-1, "read", 0, 0}), (Ids{2, 1}));
  EXPECT_EQ(ids({7, "read", 0, 0}), (Ids{1}));
  EXPECT_EQ(ids({-1, "", kT0 + 10, kT0 + 30}), (Ids{3, 2})) << "from inclusive, to exclusive";
}

TEST_F(AuthTest, AuditRowsCannotBeUpdated) {
  ASSERT_TRUE(audit().append({7, "update", "record", 42, ""}, kT0).has_value());
  auto changed = db().exec("UPDATE audit_log SET actor_user_id = 8");
  ASSERT_FALSE(changed.has_value()) << "the trigger must refuse an UPDATE";
  EXPECT_NE(changed.error().message.find("append-only"), std::string::npos) << changed.error().message;
  EXPECT_EQ(count("SELECT actor_user_id FROM audit_log"), 7);
}

// Erasing a child blanks the addresses of its entries (schema/009): that, and only that, is allowed.
TEST_F(AuthTest, AnAuditRowsAddressMayOnlyBeBlanked) {
  ASSERT_TRUE(audit().append({7, "login", "session", 3, "203.0.113.5"}, kT0).has_value());
  EXPECT_FALSE(db().exec("UPDATE audit_log SET address = '198.51.100.1'").has_value()) << "another address";
  EXPECT_FALSE(db().exec("UPDATE audit_log SET address = '', action = 'logout'").has_value()) << "blanked with another change";
  ASSERT_TRUE(db().exec("UPDATE audit_log SET address = ''").has_value());
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE address = '' AND action = 'login' AND actor_user_id = 7"), 1);
}

TEST_F(AuthTest, AuditRowsCannotBeDeleted) {
  ASSERT_TRUE(audit().append({7, "delete", "record", 42, ""}, kT0).has_value());
  auto deleted = db().exec("DELETE FROM audit_log");
  ASSERT_FALSE(deleted.has_value()) << "the trigger must refuse a DELETE";
  EXPECT_NE(deleted.error().message.find("append-only"), std::string::npos) << deleted.error().message;
  EXPECT_EQ(count("SELECT count(*) FROM audit_log"), 1);
}

TEST_F(AuthTest, AuditRowsCannotBeReplaced) {
  ASSERT_TRUE(audit().append({7, "delete", "child", 42, ""}, kT0).has_value());
  const std::int64_t id = count("SELECT id FROM audit_log");
  // REPLACE deletes the old row without the delete trigger: the insert trigger must catch it.
  auto replaced = db().exec(
      "INSERT OR REPLACE INTO audit_log (id, at_s, actor_user_id, action, object_kind, object_id)"
      " VALUES (" +
      std::to_string(id) + ", 0, 7, 'read', 'child', 42)");
  ASSERT_FALSE(replaced.has_value()) << "the trigger must refuse a REPLACE";
  EXPECT_NE(replaced.error().message.find("append-only"), std::string::npos) << replaced.error().message;
  auto entries = audit().list(10);
  ASSERT_TRUE(entries && entries->size() == 1u);
  EXPECT_EQ(entries->front().action, "delete");
}

TEST_F(AuthTest, AuditActionsAndKindsAreWordsNotContent) {
  auto text = audit().append({7, "read Xiaoming's notes", "child", 1, ""}, kT0);
  ASSERT_FALSE(text.has_value());
  EXPECT_EQ(text.error().kind, AuthError::Kind::bad_input);
  EXPECT_FALSE(audit().append({7, "Read", "child", 1, ""}, kT0).has_value());
  EXPECT_FALSE(audit().append({7, "read", "", 1, ""}, kT0).has_value());
  EXPECT_FALSE(audit().append({-1, "read", "child", 1, ""}, kT0).has_value());
  EXPECT_TRUE(audit().append({0, "login_failed", "session", 0, ""}, kT0).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM audit_log"), 1);
  // The schema refuses free text too, should a caller bypass AuditLog.
  EXPECT_FALSE(db().exec("INSERT INTO audit_log (at_s, actor_user_id, action, object_kind, object_id)"
                         " VALUES (0, 0, 'read', 'notes about Xiaoming', 1)")
                   .has_value());
}

TEST_F(AuthTest, AuditEntriesOutliveTheUserTheyName) {
  const User c = child();
  ASSERT_TRUE(audit().append({0, "create", "user", c.id, ""}, kT0).has_value());
  ASSERT_TRUE(db().exec("DELETE FROM users WHERE id = " + std::to_string(c.id)).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE object_id = " + std::to_string(c.id)), 1);
}

}  // namespace
}  // namespace fayin::auth
