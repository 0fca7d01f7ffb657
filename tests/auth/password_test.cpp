// Passwords: the length rule counts code points, hashes are argon2id with a fresh salt and verify only the
// right password, parameters that differ ask for a rehash, one-time passwords avoid look-alike characters.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "auth/password.hpp"

namespace fayin::auth {
namespace {

std::string repeat(std::string_view s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

TEST(Password, LengthRuleCountsCodePointsNotBytes) {
  EXPECT_TRUE(check_password(repeat("字", 12)).has_value()) << "12 Chinese characters (36 bytes) are 12 characters";
  auto eleven = check_password(repeat("字", 11));  // 33 bytes, but 11 characters
  ASSERT_FALSE(eleven.has_value());
  EXPECT_EQ(eleven.error().kind, AuthError::Kind::bad_input);
  EXPECT_EQ(eleven.error().message, "password: 11 characters, at least 12 are required");
  EXPECT_TRUE(check_password("abcdefghijkl").has_value());
}

TEST(Password, ShortPasswordMessageNamesTheLengthAndTheRule) {
  auto nine = check_password("123456789");
  ASSERT_FALSE(nine.has_value());
  EXPECT_EQ(nine.error().message, "password: 9 characters, at least 12 are required");
  auto empty = check_password("");
  ASSERT_FALSE(empty.has_value());
  EXPECT_EQ(empty.error().message, "password: 0 characters, at least 12 are required");
}

TEST(Password, InvalidUtf8AndOversizedPasswordsAreRefused) {
  auto invalid = check_password("abcdefghijkl\xff");
  ASSERT_FALSE(invalid.has_value());
  EXPECT_NE(invalid.error().message.find("not valid UTF-8"), std::string::npos) << invalid.error().message;
  EXPECT_FALSE(check_password(std::string(kMaxPasswordBytes + 1, 'a')).has_value());
  EXPECT_TRUE(check_password(std::string(kMaxPasswordBytes, 'a')).has_value());
}

TEST(Password, HashIsArgon2idWithAFreshSaltAndVerifiesOnlyTheRightPassword) {
  auto a = hash_password("correct horse battery");
  auto b = hash_password("correct horse battery");
  ASSERT_TRUE(a.has_value() && b.has_value());
  EXPECT_TRUE(a->starts_with("$argon2id$")) << *a;
  EXPECT_NE(a->find("m=65536,t=2,p=1"), std::string::npos) << "interactive limits: " << *a;
  EXPECT_NE(*a, *b) << "each hash has its own salt";
  EXPECT_EQ(a->find("correct horse"), std::string::npos);
  EXPECT_TRUE(verify_password(*a, "correct horse battery"));
  EXPECT_TRUE(verify_password(*b, "correct horse battery"));
  EXPECT_FALSE(verify_password(*a, "correct horse batterY"));
  EXPECT_FALSE(verify_password(*a, ""));
  EXPECT_FALSE(verify_password("", "correct horse battery"));
  EXPECT_FALSE(verify_password("$argon2id$garbage", "correct horse battery"));
}

TEST(Password, OnlyHashesWithOtherParametersNeedARehash) {
  auto current = hash_password("correct horse battery");
  ASSERT_TRUE(current.has_value());
  EXPECT_FALSE(needs_rehash(*current));
  std::string more_passes = *current;
  more_passes.replace(more_passes.find("t=2"), 3, "t=3");
  EXPECT_TRUE(needs_rehash(more_passes));
  std::string less_memory = *current;
  less_memory.replace(less_memory.find("m=65536"), 7, "m=32768");
  EXPECT_TRUE(needs_rehash(less_memory));
}

TEST(Password, OneTimePasswordsAreLongRandomAndUnambiguous) {
  std::set<std::string> seen;
  std::set<char> used;
  for (int i = 0; i < 2000; ++i) {
    const std::string p = random_password();
    ASSERT_EQ(p.size(), kOneTimePasswordLength);
    EXPECT_GE(p.size(), 20u);
    for (char c : p) {
      ASSERT_NE(kOneTimePasswordAlphabet.find(c), std::string_view::npos) << p;
      ASSERT_EQ(std::string_view("0O1Iil").find(c), std::string_view::npos) << "look-alike in " << p;
      used.insert(c);
    }
    EXPECT_TRUE(check_password(p).has_value());
    seen.insert(p);
  }
  EXPECT_EQ(seen.size(), 2000u);
  // 40000 draws from 54 characters: every one appears unless the sampling is broken.
  EXPECT_EQ(used.size(), kOneTimePasswordAlphabet.size());
}

}  // namespace
}  // namespace fayin::auth
