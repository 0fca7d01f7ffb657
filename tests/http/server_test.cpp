// The server end to end over 127.0.0.1: every test starts its own Server on a free port and stops it.
// Timing bounds are generous (seconds for sub-second limits): they catch a missing timeout, not a slow CI.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "http/upgrade.hpp"
#include "http/web_files.hpp"
#include "server_fixture.hpp"
#include "test_client.hpp"

namespace fayin::http::testing {
namespace {

using Clock = std::chrono::steady_clock;

nlohmann::json json_of(const Response& response) { return nlohmann::json::parse(response.body()); }

// A JSON error body: {"error": code, "detail": "..."}.
void expect_json_error(const std::optional<Response>& response, unsigned status, std::string_view code) {
  ASSERT_TRUE(response.has_value()) << "no response";
  EXPECT_EQ(response->result_int(), status) << response->body();
  EXPECT_EQ(header(*response, "Content-Type"), "application/json");
  const auto body = json_of(*response);
  EXPECT_EQ(body.at("error"), code);
  EXPECT_FALSE(body.at("detail").get<std::string>().empty());
  EXPECT_FALSE(header(*response, "X-Request-Id").empty());
}

// Counters are bumped when a write completes, which can be just after the client has read the bytes.
template <class Predicate>
bool eventually(Predicate predicate) {
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (!predicate() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return predicate();
}

std::string get_request(std::string_view target) { return fmt::format("GET {} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", target); }

TEST(HttpServer, RoundTripCarriesRequestIdAndServerHeader) {
  TestServer server;
  RawClient client(server.port());
  ASSERT_TRUE(client.send(get_request("/api/v1/hello")));
  const auto first = client.read_response();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->result_int(), 200u);
  EXPECT_EQ(json_of(*first), nlohmann::json({{"hello", "world"}}));
  EXPECT_EQ(header(*first, "Server"), "fayin");
  EXPECT_TRUE(std::regex_match(header(*first, "X-Request-Id"), std::regex("r-[0-9]{8}")));
  EXPECT_TRUE(first->keep_alive());

  ASSERT_TRUE(client.send(get_request("/api/v1/hello")));  // same connection: keep-alive
  const auto second = client.read_response();
  ASSERT_TRUE(second.has_value());
  EXPECT_NE(header(*second, "X-Request-Id"), header(*first, "X-Request-Id"));
}

TEST(HttpServer, RouteParametersAndQueryAreDecoded) {
  TestServer server;
  const auto response = request(server.port(), "GET", "/api/v1/items/ab%20c?q=ni3+hao3");
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(json_of(*response), nlohmann::json({{"id", "ab c"}, {"q", "ni3 hao3"}}));
}

TEST(HttpServer, UnknownPathIs404Json) {
  TestServer server;
  expect_json_error(request(server.port(), "GET", "/api/v1/nothing"), 404, "not_found");
}

TEST(HttpServer, WrongMethodIs405JsonWithAllow) {
  TestServer server;
  const auto response = request(server.port(), "DELETE", "/api/v1/hello");
  expect_json_error(response, 405, "method_not_allowed");
  EXPECT_EQ(header(*response, "Allow"), "GET, HEAD");
}

TEST(HttpServer, HeadOfGetRouteHasLengthButNoBody) {
  TestServer server;
  const auto response = request(server.port(), "HEAD", "/api/v1/hello");
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(response->result_int(), 200u);
  EXPECT_EQ(header(*response, "Content-Length"), std::to_string(std::string(R"({"hello":"world"})").size()));
  EXPECT_TRUE(response->body().empty());
}

TEST(HttpServer, InvalidPercentEncodingIs400) {
  TestServer server;
  expect_json_error(request(server.port(), "GET", "/api/v1/items/a%zz"), 400, "bad_target");
  expect_json_error(request(server.port(), "GET", "/api/v1/items/a%00"), 400, "bad_target");
}

TEST(HttpServer, MalformedRequestLineIs400) {
  TestServer server;
  RawClient client(server.port());
  ASSERT_TRUE(client.send("GET /\x01 HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  expect_json_error(client.read_response(), 400, "bad_request");
}

TEST(HttpServer, OversizedHeaderIs431Json) {
  TestServer server;
  RawClient client(server.port());
  ASSERT_TRUE(client.send(
      fmt::format("GET /api/v1/hello HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Pad: {}\r\n\r\n", std::string(Limits{}.header_bytes + 1000, 'a'))));
  expect_json_error(client.read_response(), 431, "header_too_large");
}

TEST(HttpServer, OversizedBodyIs413Json) {
  TestServer server;
  RawClient client(server.port());
  // The declared length is over the limit; the server answers without waiting for the body.
  ASSERT_TRUE(client.send(
      fmt::format("POST /api/v1/echo HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n[1,",
                  Limits{}.body_bytes + 1)));
  expect_json_error(client.read_response(), 413, "body_too_large");
}

TEST(HttpServer, JsonBodyIsEchoed) {
  TestServer server;
  const auto response = request(server.port(), "POST", "/api/v1/echo", "Content-Type: application/json\r\n", R"({"a":[1,2]})");
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(response->result_int(), 200u);
  EXPECT_EQ(json_of(*response), nlohmann::json::parse(R"({"a":[1,2]})"));
}

TEST(HttpServer, DeepJsonIs400NamingTheDepth) {
  TestServer server;
  const std::string deep = std::string(100, '[') + std::string(100, ']');
  const auto response = request(server.port(), "POST", "/api/v1/echo", "Content-Type: application/json\r\n", deep);
  expect_json_error(response, 400, "json_too_deep");
  EXPECT_NE(json_of(*response).at("detail").get<std::string>().find("32"), std::string::npos);
}

TEST(HttpServer, MalformedJsonIs400NamingTheByte) {
  TestServer server;
  const auto response = request(server.port(), "POST", "/api/v1/echo", "Content-Type: application/json\r\n", R"({"a":})");
  expect_json_error(response, 400, "malformed_json");
  EXPECT_NE(json_of(*response).at("detail").get<std::string>().find("byte"), std::string::npos);
}

TEST(HttpServer, WrongContentTypeIs415) {
  TestServer server;
  expect_json_error(request(server.port(), "POST", "/api/v1/echo", "Content-Type: text/plain\r\n", "{}"), 415, "unsupported_media_type");
}

// DESIGN.md §6: Beast 1.74 asserts on a chunked body whose last chunk is split across reads. The server must
// refuse chunked bodies without parsing them and stay up.
TEST(HttpServer, ChunkedBodyWithSplitLastChunkIsRefusedAndServerStaysUp) {
  TestServer server;
  RawClient client(server.port());
  ASSERT_TRUE(
      client.send("POST /api/v1/echo HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                  "Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r"));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  client.send("\n\r\n");  // may fail: the server can already have answered and closed
  expect_json_error(client.read_response(), 411, "chunked_body_refused");

  const auto after = request(server.port(), "GET", "/healthz");
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(after->result_int(), 200u);
}

TEST(HttpServer, SlowlorisIsCutOffWhileOthersAreServed) {
  TestServer server(short_limits());  // request timeout 1 s
  RawClient slow(server.port());
  const std::string header = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + std::string(100, 'a');
  const auto start = Clock::now();
  bool closed = false;
  for (std::size_t i = 0; i < header.size() && !closed; ++i) {
    slow.send(std::string_view(header).substr(i, 1));
    closed = slow.closed_within(std::chrono::milliseconds(200));
    if (i == 2) {  // mid-attack, another client is served normally
      const auto other = request(server.port(), "GET", "/healthz");
      ASSERT_TRUE(other.has_value());
      EXPECT_EQ(other->result_int(), 200u);
    }
  }
  const auto elapsed = Clock::now() - start;
  EXPECT_TRUE(closed);
  EXPECT_LT(elapsed, std::chrono::seconds(5));  // 1 s limit; 20 bytes at 200 ms would take 20 s
  const auto after = request(server.port(), "GET", "/healthz");
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(after->result_int(), 200u);
}

TEST(HttpServer, IdleKeepAliveConnectionIsClosed) {
  TestServer server(short_limits());  // idle timeout 500 ms
  RawClient client(server.port());
  ASSERT_TRUE(client.send(get_request("/healthz")));
  ASSERT_TRUE(client.read_response().has_value());
  EXPECT_TRUE(client.closed_within(std::chrono::seconds(5)));
}

TEST(HttpServer, SilentConnectionIsClosedAfterTheFirstByteTimeout) {
  TestServer server(short_limits());  // handshake / first-byte timeout 500 ms
  RawClient client(server.port());
  ASSERT_TRUE(client.connected());
  EXPECT_TRUE(client.closed_within(std::chrono::seconds(5)));
}

TEST(HttpServer, ConnectionsOverTheLimitGet503Json) {
  Limits limits;
  limits.max_connections = 2;
  TestServer server(limits);
  RawClient a(server.port());
  RawClient b(server.port());
  for (RawClient* client : {&a, &b}) {  // answered, so both are accepted and counted
    ASSERT_TRUE(client->send(get_request("/healthz")));
    ASSERT_TRUE(client->read_response().has_value());
  }
  RawClient c(server.port());
  expect_json_error(c.read_response(), 503, "too_many_connections");
  EXPECT_EQ(server.metrics().connections_refused.load(), 1u);
  ASSERT_TRUE(a.send(get_request("/healthz")));  // the connections within the limit still work
  ASSERT_TRUE(a.read_response().has_value());
}

TEST(HttpServer, StaticFilesCarryMimeTypeAndCacheControl) {
  TestServer server;
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"/", "text/html; charset=utf-8"},
      {"/index.html", "text/html; charset=utf-8"},
      {"/js/app.js", "text/javascript; charset=utf-8"},
      {"/js/page_head.js", "text/javascript; charset=utf-8"},
      {"/css/style.css", "text/css; charset=utf-8"},
      {"/node_modules/lib/main.js", "text/javascript; charset=utf-8"},
  };
  for (const auto& [path, type] : expected) {
    const auto response = request(server.port(), "GET", path);
    ASSERT_TRUE(response.has_value()) << path;
    EXPECT_EQ(response->result_int(), 200u) << path;
    EXPECT_EQ(header(*response, "Content-Type"), type) << path;
    const bool html = type.starts_with("text/html");
    EXPECT_EQ(header(*response, "Cache-Control"), html ? "no-cache" : "public, max-age=3600") << path;
    EXPECT_FALSE(header(*response, "ETag").empty()) << path;
  }
}

TEST(HttpServer, OnlyTheFilesThePagesUseAreServed) {
  TestServer server;
  // What the import map reaches: its file, what that imports, the prefix's file a module imports and its import.
  for (const char* path :
       {"/node_modules/lib/main.js", "/node_modules/lib/dep.js", "/node_modules/lib/addons/part.js", "/node_modules/lib/util/x.js"}) {
    const auto response = request(server.port(), "GET", path);
    ASSERT_TRUE(response.has_value()) << path;
    EXPECT_EQ(response->result_int(), 200u) << path;
  }
  for (const char* path : {"/README.md", "/package.json", "/package-lock.json", "/data.json", "/a.wasm", "/img.png", "/notes.txt",
                           "/node_modules/lib/package.json", "/node_modules/lib/addons/unused.js", "/sub/inner.txt"})
    expect_json_error(request(server.port(), "GET", path), 404, "not_found");
}

TEST(HttpServer, EveryResponseCarriesTheSecurityHeadersAndPagesThePolicy) {
  TestServer server;
  const std::string policy = header(*request(server.port(), "GET", "/index.html"), "Content-Security-Policy");
  EXPECT_NE(policy.find("default-src 'self'"), std::string::npos) << policy;
  EXPECT_NE(policy.find("script-src 'self' 'wasm-unsafe-eval' " + csp_sha256(kTestImportMap)), std::string::npos) << policy;
  for (const char* directive : {"frame-ancestors 'none'", "object-src 'none'", "base-uri 'none'"})
    EXPECT_NE(policy.find(directive), std::string::npos) << directive << " in " << policy;
  for (const char* path : {"/", "/js/app.js", "/api/v1/hello", "/api/v1/nothing", "/healthz"}) {
    const auto response = request(server.port(), "GET", path);
    ASSERT_TRUE(response.has_value()) << path;
    EXPECT_EQ(header(*response, "X-Content-Type-Options"), "nosniff") << path;
    EXPECT_EQ(header(*response, "Referrer-Policy"), "same-origin") << path;
    EXPECT_EQ(header(*response, "Strict-Transport-Security"), "") << path << ": plain HTTP sends no HSTS";
  }
  EXPECT_EQ(header(*request(server.port(), "GET", "/api/v1/hello"), "Content-Security-Policy"), "");
}

TEST(HttpServer, MetricsRefuseAForwardedRequest) {
  TestServer server;
  expect_json_error(request(server.port(), "GET", "/metrics", "X-Forwarded-For: 203.0.113.9\r\n"), 403, "metrics_forbidden");
}

TEST(HttpServer, MatchingEtagGives304) {
  TestServer server;
  const auto first = request(server.port(), "GET", "/js/app.js");
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->body(), "import { lib } from 'lib';\nimport { part } from 'lib/addons/part.js';\n");
  const std::string etag = header(*first, "ETag");
  const auto second = request(server.port(), "GET", "/js/app.js", "If-None-Match: " + etag + "\r\n");
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->result_int(), 304u);
  EXPECT_TRUE(second->body().empty());
  EXPECT_EQ(header(*second, "ETag"), etag);
  const auto other = request(server.port(), "GET", "/js/app.js", "If-None-Match: \"nope\"\r\n");
  ASSERT_TRUE(other.has_value());
  EXPECT_EQ(other->result_int(), 200u);
}

TEST(HttpServer, TraversalOutOfTheWebDirIsRefused) {
  TestServer server;
  for (const char* target : {"/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/sub/..%2f..%2fCMakeLists.txt", "/%2E%2E%2FCMakeLists.txt",
                             "/sub/../../CMakeLists.txt"}) {
    const auto response = request(server.port(), "GET", target);
    ASSERT_TRUE(response.has_value()) << target;
    EXPECT_TRUE(response->result_int() == 400u || response->result_int() == 404u) << target;
    EXPECT_EQ(response->body().find("SECRET"), std::string::npos) << target;
  }
}

TEST(HttpServer, DotfilesDirectoriesAndApiPathsAreNotServedAsFiles) {
  TestServer server;
  expect_json_error(request(server.port(), "GET", "/.env"), 404, "not_found");
  expect_json_error(request(server.port(), "GET", "/sub"), 404, "not_found");
  expect_json_error(request(server.port(), "GET", "/sub/"), 404, "not_found");
  expect_json_error(request(server.port(), "GET", "/api/v1/file.txt"), 404, "not_found");
}

TEST(HttpServer, HealthzIsOk) {
  TestServer server;
  const auto response = request(server.port(), "GET", "/healthz");
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(response->result_int(), 200u);
  EXPECT_EQ(json_of(*response), nlohmann::json({{"status", "ok"}}));
}

TEST(HttpServer, MetricsShowCountersAndHistogram) {
  TestServer server;
  ASSERT_TRUE(request(server.port(), "GET", "/api/v1/hello").has_value());
  ASSERT_TRUE(request(server.port(), "GET", "/api/v1/nothing").has_value());
  ASSERT_TRUE(eventually([&] { return server.metrics().requests_total.load() == 2; }));
  const auto response = request(server.port(), "GET", "/metrics");
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(response->result_int(), 200u);
  EXPECT_TRUE(header(*response, "Content-Type").starts_with("text/plain; version=0.0.4"));
  const std::string& text = response->body();
  EXPECT_NE(text.find("fayin_requests_total 2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("fayin_responses_4xx_total 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("fayin_connections_total 3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("fayin_connections_open "), std::string::npos) << text;
  EXPECT_NE(text.find("fayin_request_duration_seconds_bucket{le=\"+Inf\"} 2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("fayin_request_duration_seconds_count 2\n"), std::string::npos) << text;
}

TEST(HttpServer, ResponseFromAnotherThreadArrives) {
  TestServer server;
  const auto response = request(server.port(), "GET", "/api/v1/slow");
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(response->result_int(), 200u);
  EXPECT_EQ(json_of(*response), nlohmann::json({{"slow", true}}));
}

TEST(HttpServer, HandlerExceptionIs500JsonAndServerContinues) {
  TestServer server;
  expect_json_error(request(server.port(), "GET", "/api/v1/throws"), 500, "internal_error");
  EXPECT_TRUE(eventually([&] { return server.metrics().responses_5xx.load() == 1; }));
  const auto after = request(server.port(), "GET", "/api/v1/hello");
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(after->result_int(), 200u);
}

TEST(HttpServer, HandlerThatDropsItsRespondGets500) {
  TestServer server;
  expect_json_error(request(server.port(), "GET", "/api/v1/silent"), 500, "no_response");
}

TEST(HttpServer, GracefulStopLetsTheSlowRequestFinish) {
  TestServer server(short_limits());
  std::optional<Response> slow;
  std::thread client([&] { slow = request(server.port(), "GET", "/api/v1/slow"); });
  const auto wait_until = Clock::now() + std::chrono::seconds(5);
  while (server.slow_started() == 0 && Clock::now() < wait_until) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(server.slow_started(), 1);

  std::thread stopper([&] { server.server().stop(); });  // from a thread that is not the server's
  stopper.join();
  // New connections are refused once the listener has closed (or closed at once without an answer).
  bool refused = false;
  for (int attempt = 0; attempt < 100 && !refused; ++attempt) {
    RawClient late(server.port());
    refused = !late.connected() || (late.send(get_request("/healthz")) && !late.read_response(1s).has_value());
    if (!refused) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(refused);

  client.join();
  ASSERT_TRUE(slow.has_value());
  EXPECT_EQ(slow->result_int(), 200u);
  EXPECT_FALSE(slow->keep_alive());
  EXPECT_TRUE(server.stop_and_wait(std::chrono::seconds(5)));
  EXPECT_TRUE(server.hook_called());
}

TEST(HttpServer, StopClosesIdleConnectionsAndRunReturns) {
  TestServer server;  // default limits: the idle timeout (60 s) would not close it
  RawClient idle(server.port());
  ASSERT_TRUE(idle.send(get_request("/healthz")));
  ASSERT_TRUE(idle.read_response().has_value());
  server.server().stop();
  EXPECT_TRUE(idle.closed_within(std::chrono::seconds(5)));
  EXPECT_TRUE(server.stop_and_wait(std::chrono::seconds(5)));
}

TEST(HttpServer, WebSocketUpgradeIsHandedOver) {
  TestServer server;
  const auto echoed = websocket_echo(server.port(), "/api/v1/stream", "ni3 hao3", false);
  ASSERT_TRUE(echoed.has_value());
  EXPECT_EQ(*echoed, "ni3 hao3");
}

TEST(HttpServer, WebSocketUpgradeToAnotherPathIs404) {
  TestServer server;
  EXPECT_FALSE(websocket_echo(server.port(), "/api/v1/other", "x", false).has_value());
  const auto response = request(server.port(), "GET", "/api/v1/other",
                                "Connection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n");
  expect_json_error(response, 404, "not_found");
}

TEST(HttpServer, PlainGetOfTheStreamPathIs426) {
  TestServer server;
  const auto response = request(server.port(), "GET", "/api/v1/stream");
  expect_json_error(response, 426, "upgrade_required");
  EXPECT_EQ(header(*response, "Upgrade"), "websocket");
}

TEST(HttpServer, TlsGetOfHealthz) {
  const auto certificate = test_certificate();
  if (!certificate) GTEST_SKIP() << "the openssl CLI could not make a certificate";
  TestServer server(Limits{}, certificate);
  const auto response = https_get(server.port(), "/healthz");
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(response->result_int(), 200u);
  EXPECT_EQ(nlohmann::json::parse(response->body()), nlohmann::json({{"status", "ok"}}));
  EXPECT_FALSE(header(*response, "X-Request-Id").empty());
  EXPECT_EQ(header(*response, "Strict-Transport-Security"), "max-age=31536000; includeSubDomains") << "fayin terminates TLS here";
}

TEST(HttpServer, TlsWebSocketUpgradeIsHandedOver) {
  const auto certificate = test_certificate();
  if (!certificate) GTEST_SKIP() << "the openssl CLI could not make a certificate";
  TestServer server(Limits{}, certificate);
  const auto echoed = websocket_echo(server.port(), "/api/v1/stream", "wss", true);
  ASSERT_TRUE(echoed.has_value());
  EXPECT_EQ(*echoed, "wss");
}

TEST(HttpServer, StartErrorsNameTheAddressOrFile) {
  TestServer running;
  Router router;
  Metrics metrics;
  ServerOptions taken;
  taken.port = running.port();
  Server second(taken, router, metrics, WebSocketHandlers{});
  const auto bound = second.start();
  ASSERT_FALSE(bound.has_value());
  EXPECT_EQ(bound.error(), fmt::format("--listen 127.0.0.1:{}: Address already in use", running.port()));

  ServerOptions tls;
  tls.port = 0;
  tls.tls = TlsFiles{.certificate_chain = "/nonexistent/cert.pem", .private_key = "/nonexistent/key.pem"};
  Server third(tls, router, metrics, WebSocketHandlers{});
  const auto loaded = third.start();
  ASSERT_FALSE(loaded.has_value());
  EXPECT_NE(loaded.error().find("/nonexistent/cert.pem"), std::string::npos) << loaded.error();
}

}  // namespace
}  // namespace fayin::http::testing
