#include "http/json_body.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace fayin::http {
namespace {

ApiRequest json_request(std::string body, std::string content_type = "application/json") {
  ApiRequest request;
  request.method = "POST";
  request.content_type = std::move(content_type);
  request.body = std::move(body);
  return request;
}

std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(JsonBody, ParsesAnObjectWithCharsetParameter) {
  const auto parsed = parse_json_body(json_request(R"({"text":"ni3 hao3"})", "Application/JSON; charset=utf-8"));
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->at("text"), "ni3 hao3");
}

TEST(JsonBody, WrongContentTypeIs415) {
  const auto parsed = parse_json_body(json_request("{}", "text/plain"));
  ASSERT_FALSE(parsed.has_value());
  EXPECT_EQ(parsed.error().status, 415);
  EXPECT_EQ(nlohmann::json::parse(parsed.error().body).at("error"), "unsupported_media_type");
}

TEST(JsonBody, NestingAtTheLimitIsAcceptedAndOneDeeperRefused) {
  EXPECT_TRUE(parse_json_body(json_request(nested(kMaxJsonDepth))).has_value());
  const auto deep = parse_json_body(json_request(nested(kMaxJsonDepth + 1)));
  ASSERT_FALSE(deep.has_value());
  EXPECT_EQ(deep.error().status, 400);
  const auto body = nlohmann::json::parse(deep.error().body);
  EXPECT_EQ(body.at("error"), "json_too_deep");
  EXPECT_NE(body.at("detail").get<std::string>().find("32"), std::string::npos);
}

TEST(JsonBody, VeryDeepNestingIsRefusedWithoutBuildingIt) {
  const auto deep = parse_json_body(json_request(std::string(1'000'000, '[')));
  ASSERT_FALSE(deep.has_value());
  EXPECT_EQ(deep.error().status, 400);
}

TEST(JsonBody, BracketsInsideStringsDoNotCount) {
  const std::string body = R"({"a":"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\"{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{"})";
  EXPECT_TRUE(parse_json_body(json_request(body), 2).has_value());
  EXPECT_EQ(find_nesting_over(R"(["\\"],[[[)", 2), 9u);  // an escaped backslash does not escape the quote
}

// A 400 "malformed_json" whose detail says detail_part.
void expect_malformed(const std::string& request_body, const std::string& detail_part) {
  const auto parsed = parse_json_body(json_request(request_body));
  ASSERT_FALSE(parsed.has_value()) << request_body;
  EXPECT_EQ(parsed.error().status, 400);
  const auto body = nlohmann::json::parse(parsed.error().body);
  EXPECT_EQ(body.at("error"), "malformed_json");
  EXPECT_NE(body.at("detail").get<std::string>().find(detail_part), std::string::npos) << body.dump();
}

TEST(JsonBody, MalformedJsonNamesTheBytePosition) { expect_malformed(R"({"a": tru})", "byte 10"); }

// Found by fuzz/json_body_fuzz.cpp: nlohmann reports "1e400" as out_of_range 406, which escaped parse_json_body
// (it caught parse_error only) and became a 500.
TEST(JsonBody, NumberBeyondDoubleIs400) { expect_malformed(R"({"speed": [1, -1e400]})", "outside the range of a double"); }

}  // namespace
}  // namespace fayin::http
