#include "http/target.hpp"

#include <gtest/gtest.h>

namespace fayin::http {
namespace {

TEST(Target, DecodesPathAndQuery) {
  const auto target = parse_target("/api/v1/clips/ab%2012?text=ni3+hao3&speed=0.5&flag");
  ASSERT_TRUE(target.has_value()) << target.error();
  EXPECT_EQ(target->path, "/api/v1/clips/ab 12");
  EXPECT_EQ(target->query.at("text"), "ni3 hao3");
  EXPECT_EQ(target->query.at("speed"), "0.5");
  EXPECT_EQ(target->query.at("flag"), "");
}

TEST(Target, RefusesInvalidPercentEncodingNulAndDotDot) {
  EXPECT_FALSE(parse_target("/a%2").has_value());
  EXPECT_FALSE(parse_target("/a%zz").has_value());
  EXPECT_FALSE(parse_target("/a%00b").has_value());
  EXPECT_FALSE(parse_target("/../etc/passwd").has_value());
  EXPECT_FALSE(parse_target("/a/%2e%2e/b").has_value());
  EXPECT_FALSE(parse_target("/a/%2E%2E").has_value());
  EXPECT_FALSE(parse_target("/a?x=%g1").has_value());
  EXPECT_FALSE(parse_target("http://example.com/").has_value());
  EXPECT_TRUE(parse_target("/a/..b/c.d").has_value());  // only a whole ".." segment climbs
}

}  // namespace
}  // namespace fayin::http
