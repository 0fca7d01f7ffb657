#include "http/origin.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fayin::http {
namespace {

OriginRequest post(std::string_view origin, std::string_view host = "127.0.0.1:8080") {
  return {.method = "POST", .origin = origin, .host = host};
}

TEST(Origin, ReadsAreNeverChecked) {
  EXPECT_FALSE(origin_refusal({.method = "GET", .origin = "https://evil.example", .host = "127.0.0.1:8080", .has_cookie = true}));
  EXPECT_FALSE(origin_refusal({.method = "HEAD", .origin = "", .host = "h", .has_cookie = true}));
}

TEST(Origin, OwnOriginPasses) {
  EXPECT_FALSE(origin_refusal(post("http://127.0.0.1:8080")));
  EXPECT_FALSE(origin_refusal(post("http://LOCALHOST:8080", "localhost:8080")));
  // Behind a TLS proxy the browser's scheme is https while fayin speaks plain HTTP.
  EXPECT_FALSE(origin_refusal(post("https://clinic.example", "clinic.example")));
}

TEST(Origin, ForeignOriginIsRefusedWithBothNamed) {
  const auto refusal = origin_refusal(post("http://evil.example", "127.0.0.1:8080"));
  ASSERT_TRUE(refusal);
  EXPECT_NE(refusal->find("'http://evil.example'"), std::string::npos) << *refusal;
  EXPECT_NE(refusal->find("127.0.0.1:8080"), std::string::npos) << *refusal;
  EXPECT_TRUE(origin_refusal(post("http://127.0.0.1:8081")));    // another port is another origin
  EXPECT_TRUE(origin_refusal(post("null")));                     // sandboxed frames, file: pages
  EXPECT_TRUE(origin_refusal(post("http://127.0.0.1:8080/x")));  // not an origin
  EXPECT_TRUE(origin_refusal(post("http://127.0.0.1:8080", "")));
}

TEST(Origin, TlsWantsHttps) {
  OriginRequest r = post("http://clinic.example", "clinic.example");
  r.tls = true;
  EXPECT_TRUE(origin_refusal(r));
  r.origin = "https://clinic.example";
  EXPECT_FALSE(origin_refusal(r));
}

TEST(Origin, MissingOriginPassesOnlyWithoutCookie) {
  EXPECT_FALSE(origin_refusal(post("")));
  OriginRequest r = post("");
  r.has_cookie = true;
  const auto refusal = origin_refusal(r);
  ASSERT_TRUE(refusal);
  EXPECT_NE(refusal->find("missing"), std::string::npos) << *refusal;
}

TEST(Origin, WebSocketHandshakeIsCheckedThoughItIsAGet) {
  OriginRequest r{.method = "GET", .origin = "http://evil.example", .host = "127.0.0.1:8080", .websocket = true};
  EXPECT_TRUE(origin_refusal(r));
  r.origin = "http://127.0.0.1:8080";
  EXPECT_FALSE(origin_refusal(r));
}

TEST(Host, IpLiteralsLocalhostAndPublicNamesPassOtherNamesAreRefused) {
  const std::vector<std::string> none;
  EXPECT_FALSE(host_refusal("127.0.0.1:8080", none));
  EXPECT_FALSE(host_refusal("10.0.0.7", none));
  EXPECT_FALSE(host_refusal("[::1]:8080", none));
  EXPECT_FALSE(host_refusal("LocalHost:8080", none));
  const auto rebound = host_refusal("evil.example:8080", none);
  ASSERT_TRUE(rebound);
  EXPECT_NE(rebound->find("'evil.example:8080'"), std::string::npos) << *rebound;
  EXPECT_TRUE(host_refusal("", none));
  EXPECT_TRUE(host_refusal("1.2.3.4.evil.example", none));
  EXPECT_TRUE(host_refusal("127.0.0.1.", none));
  const std::vector<std::string> clinic = {"fayin.clinic.example"};
  EXPECT_FALSE(host_refusal("Fayin.Clinic.Example", clinic));
  EXPECT_FALSE(host_refusal("fayin.clinic.example:443", clinic));
  EXPECT_TRUE(host_refusal("clinic.example", clinic));
}

}  // namespace
}  // namespace fayin::http
