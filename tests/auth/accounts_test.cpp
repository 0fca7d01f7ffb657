// Users: names, roles, password rules, duplicates, the first admin, password changes and disabling.
#include <gtest/gtest.h>

#include "auth/password.hpp"
#include "auth_fixture.hpp"

namespace fayin::auth {
namespace {

TEST(Role, ParsesExactlyTheFourRoles) {
  for (Role r : {Role::admin, Role::teacher, Role::rater, Role::child}) EXPECT_EQ(parse_role(to_string(r)), r);
  EXPECT_FALSE(parse_role("Admin").has_value());
  EXPECT_FALSE(parse_role("parent").has_value());
  EXPECT_FALSE(parse_role("").has_value());
}

TEST_F(AuthTest, AddUserStoresAnArgon2idHashNeverThePassword) {
  const User u = teacher();
  EXPECT_GT(u.id, 0);
  EXPECT_EQ(u.role, Role::teacher);
  EXPECT_FALSE(u.disabled);
  EXPECT_FALSE(u.must_change_password);
  EXPECT_EQ(u.created_s, kT0);
  auto stmt = db().prepare("SELECT password_hash FROM users WHERE id = ?1");
  ASSERT_TRUE(stmt.has_value());
  ASSERT_TRUE(*stmt->bind(1, u.id).step());
  const std::string hash = stmt->text(0);
  EXPECT_TRUE(hash.starts_with("$argon2id$")) << hash;
  EXPECT_EQ(hash.find(kGoodPassword), std::string::npos);
  EXPECT_TRUE(verify_password(hash, kGoodPassword));
}

TEST_F(AuthTest, NamesAreOneToSixtyFourCharactersOfTheLowerCaseSet) {
  for (std::string_view bad : {"Ms.Li", "", "ms li", "李老师", "ms/li", "ms'li"}) {
    auto u = accounts().add_user(bad, Role::teacher, kGoodPassword, kT0);
    ASSERT_FALSE(u.has_value()) << bad;
    EXPECT_EQ(u.error().kind, AuthError::Kind::bad_input);
    EXPECT_TRUE(u.error().message.starts_with("user name '" + std::string(bad) + "'")) << u.error().message;
  }
  EXPECT_FALSE(accounts().add_child_user(std::string(65, 'a'), kT0).has_value());
  EXPECT_TRUE(accounts().add_child_user(std::string(64, 'a'), kT0).has_value());
  EXPECT_TRUE(accounts().add_child_user("a.b_c-9", kT0).has_value());
  EXPECT_EQ(count("SELECT count(*) FROM users"), 2);
}

TEST_F(AuthTest, DuplicateNameIsAConflictThatNamesTheUser) {
  teacher("ms.li");
  auto again = accounts().add_user("ms.li", Role::rater, kGoodPassword, kT0);
  ASSERT_FALSE(again.has_value());
  EXPECT_EQ(again.error().kind, AuthError::Kind::conflict);
  EXPECT_EQ(again.error().message, "user 'ms.li' already exists");
  auto child_again = accounts().add_child_user("ms.li", kT0);
  ASSERT_FALSE(child_again.has_value());
  EXPECT_EQ(child_again.error().kind, AuthError::Kind::conflict);
  EXPECT_EQ(count("SELECT count(*) FROM users"), 1);
}

TEST_F(AuthTest, ShortPasswordIsRefusedAndNothingIsStored) {
  auto u = accounts().add_user("ms.li", Role::teacher, "123456789", kT0);
  ASSERT_FALSE(u.has_value());
  EXPECT_EQ(u.error().kind, AuthError::Kind::bad_input);
  EXPECT_EQ(u.error().message, "password: 9 characters, at least 12 are required");
  EXPECT_EQ(count("SELECT count(*) FROM users"), 0);
}

TEST_F(AuthTest, ChildrenHaveNoPassword) {
  auto with_password = accounts().add_user("kid", Role::child, kGoodPassword, kT0);
  ASSERT_FALSE(with_password.has_value());
  EXPECT_EQ(with_password.error().kind, AuthError::Kind::bad_input);
  const User c = child("kid");
  EXPECT_EQ(c.role, Role::child);
  EXPECT_EQ(count("SELECT count(*) FROM users WHERE name = 'kid' AND password_hash IS NULL"), 1);
  auto set = accounts().set_password(c.id, kGoodPassword);
  ASSERT_FALSE(set.has_value());
  EXPECT_EQ(set.error().kind, AuthError::Kind::bad_input);
}

TEST_F(AuthTest, FindAndListUsers) {
  const User t = teacher("ms.li");
  const User c = child("child-17");
  auto found = accounts().find_user("child-17");
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->id, c.id);
  auto by_id = accounts().user(t.id);
  ASSERT_TRUE(by_id.has_value());
  EXPECT_EQ(by_id->name, "ms.li");
  auto missing = accounts().find_user("nobody");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().kind, AuthError::Kind::not_found);
  EXPECT_EQ(missing.error().message, "user 'nobody' not found");
  EXPECT_EQ(accounts().user(999).error().kind, AuthError::Kind::not_found);
  auto all = accounts().list_users();
  ASSERT_TRUE(all.has_value());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].name, "ms.li");
  EXPECT_EQ((*all)[1].role, Role::child);
}

TEST_F(AuthTest, FirstAdminIsCreatedOnceWithAOneTimePassword) {
  auto first = accounts().create_first_admin(kT0);
  ASSERT_TRUE(first.has_value()) << first.error().message;
  ASSERT_TRUE(first->has_value());
  const auto& [admin, password] = **first;
  EXPECT_EQ(admin.name, "admin");
  EXPECT_EQ(admin.role, Role::admin);
  EXPECT_TRUE(admin.must_change_password);
  EXPECT_EQ(password.size(), kOneTimePasswordLength);
  auto signed_in = accounts().login("admin", password, "10.0.0.1", kT0 + 1);
  ASSERT_TRUE(signed_in.has_value()) << signed_in.error().message;
  EXPECT_TRUE(signed_in->session.user.must_change_password);

  auto second = accounts().create_first_admin(kT0 + 2);
  ASSERT_TRUE(second.has_value());
  EXPECT_FALSE(second->has_value()) << "an admin exists: nothing is created or printed";
  EXPECT_EQ(count("SELECT count(*) FROM users"), 1);
  EXPECT_TRUE(accounts().login("admin", password, "10.0.0.1", kT0 + 3).has_value()) << "the password was not reset";
}

TEST_F(AuthTest, FirstAdminIsNotCreatedWhenAnotherAdminExists) {
  ASSERT_TRUE(accounts().add_user("root", Role::admin, kGoodPassword, kT0).has_value());
  auto first = accounts().create_first_admin(kT0);
  ASSERT_TRUE(first.has_value());
  EXPECT_FALSE(first->has_value());
  EXPECT_EQ(count("SELECT count(*) FROM users WHERE name = 'admin'"), 0);
}

TEST_F(AuthTest, FirstAdminConflictsWithANonAdminNamedAdmin) {
  ASSERT_TRUE(accounts().add_user("admin", Role::teacher, kGoodPassword, kT0).has_value());
  auto first = accounts().create_first_admin(kT0);
  ASSERT_FALSE(first.has_value());
  EXPECT_EQ(first.error().kind, AuthError::Kind::conflict);
  EXPECT_NE(first.error().message.find("'admin'"), std::string::npos) << first.error().message;
}

TEST_F(AuthTest, SetPasswordClearsMustChangeAndRevokesTheOtherSessions) {
  auto created = accounts().add_user_with_one_time_password("ms.li", Role::teacher, kT0);
  ASSERT_TRUE(created.has_value());
  EXPECT_TRUE(created->first.must_change_password);
  auto here = accounts().login("ms.li", created->second, "10.0.0.1", kT0);
  auto there = accounts().login("ms.li", created->second, "10.0.0.2", kT0);
  ASSERT_TRUE(here.has_value() && there.has_value());

  auto changed = accounts().set_password(created->first.id, "a new and longer one", here->session.id);
  ASSERT_TRUE(changed.has_value()) << changed.error().message;
  auto kept = accounts().session(here->token, kT0 + 1);
  ASSERT_TRUE(kept.has_value() && kept->has_value()) << "the session that changed the password stays";
  EXPECT_FALSE((*kept)->user.must_change_password);
  auto other = accounts().session(there->token, kT0 + 1);
  ASSERT_TRUE(other.has_value());
  EXPECT_FALSE(other->has_value()) << "every other session ends with the old password";
  EXPECT_EQ(accounts().login("ms.li", created->second, "10.0.0.1", kT0 + 2).error().kind, AuthError::Kind::bad_credentials);
  EXPECT_TRUE(accounts().login("ms.li", "a new and longer one", "10.0.0.1", kT0 + 3).has_value());

  auto too_short = accounts().set_password(created->first.id, "short");
  ASSERT_FALSE(too_short.has_value());
  EXPECT_EQ(too_short.error().message, "password: 5 characters, at least 12 are required");
}

TEST_F(AuthTest, DisablingRevokesSessionsAndTheLastAdminStays) {
  auto admin = accounts().add_user("root", Role::admin, kGoodPassword, kT0);
  ASSERT_TRUE(admin.has_value());
  auto last = accounts().set_disabled(admin->id, true);
  ASSERT_FALSE(last.has_value());
  EXPECT_EQ(last.error().kind, AuthError::Kind::conflict);
  EXPECT_EQ(last.error().message, "user 'root' is the last enabled admin");

  const User t = teacher();
  auto s = accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0);
  ASSERT_TRUE(s.has_value());
  ASSERT_TRUE(accounts().set_disabled(t.id, true).has_value());
  EXPECT_TRUE(accounts().user(t.id)->disabled);
  EXPECT_EQ(count("SELECT count(*) FROM sessions"), 0);
  EXPECT_FALSE(accounts().session(s->token, kT0 + 1)->has_value());
  ASSERT_TRUE(accounts().set_disabled(t.id, false).has_value());
  EXPECT_TRUE(accounts().login("ms.li", kGoodPassword, "10.0.0.1", kT0 + 2).has_value());
}

}  // namespace
}  // namespace fayin::auth
