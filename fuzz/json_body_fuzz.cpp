// Request bodies as the API routes read them: http::parse_json_body (Content-Type, the nesting pre-scan, then
// nlohmann) and api::JsonFields / api::string_fields on the fields of the main bodies (sign-in, children,
// error records, drills, perception tests and answers). The body readers themselves are file-local to the route
// files; these are the same accessor calls with the same field lists.
//
// Checked: a body that parses nests no deeper than http::kMaxJsonDepth (counted without recursion), and its
// dump() (which recurses) and every accessor return instead of crashing.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "api/json_fields.hpp"
#include "http/json_body.hpp"

namespace {

using fayin::api::JsonFields;
using nlohmann::json;

std::size_t depth_of(const json& root) {
  std::size_t deepest = 0;
  std::vector<std::pair<const json*, std::size_t>> todo{{&root, 0}};
  while (!todo.empty()) {
    const auto [j, depth] = todo.back();
    todo.pop_back();
    if (!j->is_structured()) continue;
    deepest = std::max(deepest, depth + 1);
    for (const json& child : *j) todo.emplace_back(&child, depth + 1);
  }
  return deepest;
}

std::optional<int> parse_view(std::string_view name) {
  if (name == "front") return 0;
  if (name == "side") return 1;
  if (name == "both") return 2;
  return std::nullopt;
}

// POST /children (records_routes.cpp new_child).
void child(const json& body) {
  JsonFields f(body, "", {"pseudonym", "birth_year", "hearing", "notes", "consent", "teacher_ids"});
  (void)f.text("pseudonym");
  (void)f.integer("birth_year", 1990, 2100);
  (void)f.text("hearing");
  (void)f.text("notes", false);
  const json* consent = f.object("consent");
  (void)f.ids("teacher_ids", false);
  if (!f.ok()) return (void)f.error();
  JsonFields cf(*consent, "consent", {"given_by", "date"});
  (void)cf.text("given_by");
  (void)cf.text("date");
  if (!cf.ok()) (void)cf.error();
}

// POST /children/{id}/records and /drills (records_routes.cpp new_record, new_drill).
void record_and_drill(const json& body) {
  JsonFields r(body, "", {"target", "produced", "date", "note"});
  (void)r.text("target");
  (void)r.text("produced");
  (void)r.text("date", false);
  (void)r.text("note", false);
  if (!r.ok()) (void)r.error();

  JsonFields f(body, "", {"name", "source", "items"});
  (void)f.text("name");
  (void)f.text("source", false);
  const json* items = f.array("items");
  if (!f.ok()) return (void)f.error();
  for (std::size_t i = 0; i < items->size() && i < 64; ++i) {
    JsonFields item((*items)[i], fmt::format("items[{}]", i), {"text", "pair_with", "repetitions"});
    (void)item.text("text");
    (void)item.text("pair_with", false);
    (void)item.integer("repetitions", 1, 20, false);
    if (!item.ok()) return (void)item.error();
  }
}

// POST /perception-tests and a rater's answer (perception_routes.cpp new_test, new_answer).
void perception(const json& body) {
  JsonFields f(body, "", {"name", "kind", "items", "views", "models", "speaker", "speed", "repetitions", "raters"});
  (void)f.text("name");
  (void)f.text("kind");
  (void)f.array("items");
  (void)f.names<int>("views", parse_view, "front, side, both");
  (void)f.text("speaker", false);
  (void)f.number("speed", 0.05, 4.0, false);
  (void)f.integer("repetitions", 1, 10, false);
  (void)f.ids("raters");
  if (!f.ok()) (void)f.error();

  JsonFields a(body, "", {"trial", "first", "score", "response_ms", "view"});
  (void)a.integer("trial", 0, 9999);
  (void)a.text("first", false);
  (void)a.integer("score", 1, 5, false);
  (void)a.integer("response_ms", 0, 600000);
  (void)a.text("view", false);
  (void)a.has("view");
  if (!a.ok()) (void)a.error();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static constexpr const char* kContentTypes[] = {"application/json", "Application/JSON; charset=utf-8", " application/json ", "text/plain",
                                                  ""};
  fayin::http::ApiRequest request;
  request.method = "POST";
  request.content_type = kContentTypes[data[0] % 5];
  request.body.assign(reinterpret_cast<const char*>(data) + 1, size - 1);

  auto body = fayin::http::parse_json_body(request);
  if (!body) return 0;
  if (const std::size_t depth = depth_of(*body); depth > fayin::http::kMaxJsonDepth) {
    std::fprintf(stderr, "json_body_fuzz: a body nested %zu deep passed the %zu-level bound\n", depth, fayin::http::kMaxJsonDepth);
    std::abort();
  }
  (void)body->dump();
  (void)body->dump(-1, ' ', false, json::error_handler_t::replace);
  child(*body);
  record_and_drill(*body);
  perception(*body);
  (void)fayin::api::string_fields(request, {"name", "password"});  // POST /auth/sign-in
  return 0;
}
