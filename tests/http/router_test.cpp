#include "http/router.hpp"

#include <gtest/gtest.h>

namespace fayin::http {
namespace {

Handler noop() {
  return [](const ApiRequest&, Respond) {};
}

TEST(Router, MatchesLiteralAndParameterSegments) {
  Router router;
  router.add("GET", "/api/v1/clips/{id}", "a clip", noop());
  const RouteMatch match = router.match("GET", "/api/v1/clips/ab12");
  ASSERT_NE(match.route, nullptr);
  EXPECT_EQ(match.route->pattern, "/api/v1/clips/{id}");
  EXPECT_EQ(match.params.at("id"), "ab12");
}

TEST(Router, SuffixPatternGivesThePartBeforeTheSuffix) {
  Router router;
  router.add("GET", "/api/v1/heads/{id}.glb", "a head", noop());
  const RouteMatch match = router.match("GET", "/api/v1/heads/s01.glb");
  ASSERT_NE(match.route, nullptr);
  EXPECT_EQ(match.params.at("id"), "s01");
  EXPECT_EQ(router.match("GET", "/api/v1/heads/.glb").route, nullptr);  // the parameter must be non-empty
  EXPECT_EQ(router.match("GET", "/api/v1/heads/s01.obj").route, nullptr);
}

TEST(Router, ParameterDoesNotMatchEmptyOrExtraSegments) {
  Router router;
  router.add("GET", "/api/v1/clips/{id}", "a clip", noop());
  EXPECT_EQ(router.match("GET", "/api/v1/clips/").route, nullptr);
  EXPECT_EQ(router.match("GET", "/api/v1/clips").route, nullptr);
  EXPECT_EQ(router.match("GET", "/api/v1/clips/a/b").route, nullptr);
  EXPECT_TRUE(router.match("GET", "/api/v1/clips/a/b").allowed_methods.empty());
}

TEST(Router, LiteralRouteWinsOverParameterRoute) {
  Router router;
  router.add("GET", "/api/v1/clips/{id}", "a clip", noop());
  router.add("GET", "/api/v1/clips/recent", "recent clips", noop());
  ASSERT_NE(router.match("GET", "/api/v1/clips/recent").route, nullptr);
  EXPECT_EQ(router.match("GET", "/api/v1/clips/recent").route->pattern, "/api/v1/clips/recent");
  EXPECT_EQ(router.match("GET", "/api/v1/clips/x").route->pattern, "/api/v1/clips/{id}");
}

TEST(Router, WrongMethodListsTheAllowedOnes) {
  Router router;
  router.add("GET", "/api/v1/clips/{id}", "a clip", noop());
  router.add("DELETE", "/api/v1/clips/{id}", "forget a clip", noop());
  const RouteMatch match = router.match("POST", "/api/v1/clips/x");
  EXPECT_EQ(match.route, nullptr);
  EXPECT_EQ(match.allowed_methods, (std::vector<std::string>{"GET", "HEAD", "DELETE"}));
}

TEST(Router, HeadIsAnsweredByTheGetRoute) {
  Router router;
  router.add("GET", "/api/v1/voices", "voices", noop());
  const RouteMatch match = router.match("HEAD", "/api/v1/voices");
  ASSERT_NE(match.route, nullptr);
  EXPECT_EQ(match.route->method, "GET");
}

TEST(Router, SecondAddWithSameMethodAndPatternReplaces) {
  Router router;
  router.add("GET", "/a", "first", noop());
  router.add("GET", "/a", "second", noop());
  ASSERT_EQ(router.routes().size(), 1u);
  EXPECT_EQ(router.routes()[0].summary, "second");
}

}  // namespace
}  // namespace fayin::http
