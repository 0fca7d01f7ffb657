// The OpenAPI document names exactly the routes the API registers: every (method, path) of one is in the other.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "api/routes.hpp"
#include "store/default_speaker.hpp"

namespace fayin::api {
namespace {

TEST(OpenApi, DocumentAndRouterNameTheSameRoutes) {
  auto maker = stream::ClipMaker::open(":memory:");
  ASSERT_TRUE(maker) << maker.error();
  auto db = store::open_store(":memory:");
  ASSERT_TRUE(db) << db.error().message;
  stream::ClipCache cache;
  http::Metrics metrics;
  auto slow_db = store::open_store(":memory:");
  ASSERT_TRUE(slow_db) << slow_db.error().message;
  WorkQueue work(1);
  std::mutex db_mutex, slow_mutex;
  auth::FailureLimiter failures;
  http::Router router;
  add_routes(router, Services{**maker, cache, metrics, work, *db, db_mutex, *slow_db, slow_mutex, failures});

  std::set<std::pair<std::string, std::string>> routed, documented;
  for (const http::Route& r : router.routes()) routed.emplace(r.method, r.pattern);
  const nlohmann::json doc = nlohmann::json::parse(openapi_document());
  ASSERT_EQ(doc["openapi"].get<std::string>().substr(0, 2), "3.");
  for (const auto& [path, methods] : doc["paths"].items())
    for (const auto& [method, op] : methods.items()) {
      std::string upper = method;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      documented.emplace(upper, path);
      EXPECT_TRUE(op.contains("summary") && op["responses"].contains("500")) << upper << " " << path;
    }
  EXPECT_EQ(routed, documented);
  // The summaries agree too, so the document is not a stale copy.
  for (const http::Route& r : router.routes()) {
    std::string lower = r.method;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_EQ(doc["paths"][r.pattern][lower]["summary"], r.summary) << r.method << " " << r.pattern;
  }
}

}  // namespace
}  // namespace fayin::api
