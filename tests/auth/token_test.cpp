// Tokens: 256 random bits as 43 base64url characters, never repeating; stored as a 64-hex BLAKE2b-256.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "auth/token.hpp"

namespace fayin::auth {
namespace {

bool is_base64url(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_'; }

TEST(Token, IsFortyThreeBase64UrlCharactersWithoutPadding) {
  for (int i = 0; i < 100; ++i) {
    const std::string t = new_token();
    ASSERT_EQ(t.size(), 43u) << t;
    EXPECT_TRUE(std::all_of(t.begin(), t.end(), is_base64url)) << t;
    // 43 characters carry 258 bits; the last one holds 4 bits and 2 zero bits: one of 16 characters.
    EXPECT_NE(std::string_view("AEIMQUYcgkosw048").find(t.back()), std::string_view::npos) << t;
  }
}

TEST(Token, DoesNotRepeatInTenThousand) {
  std::set<std::string> seen;
  std::set<char> first_chars;
  for (int i = 0; i < 10000; ++i) {
    const std::string t = new_token();
    seen.insert(t);
    first_chars.insert(t.front());
  }
  EXPECT_EQ(seen.size(), 10000u);
  EXPECT_EQ(first_chars.size(), 64u) << "10000 uniform draws cover all 64 characters";
}

TEST(Token, HashIsHexBlake2b256AndDeterministic) {
  EXPECT_EQ(token_hash("abc"), "bddd813c634239723171ef3fee98579b94964e3bb1cb3e427262c8c068d52319");  // RFC 7693 BLAKE2b-256
  const std::string t = new_token();
  const std::string h = token_hash(t);
  EXPECT_EQ(h.size(), kTokenHashLength);
  EXPECT_TRUE(std::all_of(h.begin(), h.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); }));
  EXPECT_EQ(token_hash(t), h);
  EXPECT_NE(token_hash(new_token()), h);
}

}  // namespace
}  // namespace fayin::auth
