// Drills under /api/v1/drills (docs/records.md): an admin's are all, a teacher's their own. Not a child's data: their
// changes are audited, their reads are not.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>

#include "api/json_fields.hpp"
#include "api/records_handlers.hpp"
#include "api/records_json.hpp"

namespace fayin::api {
namespace {

using nlohmann::json;

std::expected<records::NewDrill, ApiResponse> new_drill(const json& body) {
  JsonFields f(body, "", {"name", "source", "items"});
  const auto name = f.text("name");
  const auto source = f.text("source", false);
  const json* items = f.array("items");
  if (!f.ok()) return std::unexpected(f.error());
  if (source && *source != "hand" && *source != "library" && *source != "proposed")
    return std::unexpected(invalid("source: one of hand, library, proposed is required"));
  if (items->empty() || items->size() > records::kMaxDrillItems)
    return std::unexpected(invalid(fmt::format("items: 1-{} items are required, not {}", records::kMaxDrillItems, items->size())));
  records::NewDrill d;
  d.name = *name;
  d.source = source.value_or("hand");
  for (std::size_t i = 0; i < items->size(); ++i) {
    JsonFields item((*items)[i], fmt::format("items[{}]", i), {"text", "pair_with", "repetitions", "hanzi", "pair_hanzi"});
    const auto text = item.text("text");
    const auto pair_with = item.text("pair_with", false);
    const auto repetitions = item.integer("repetitions", 1, records::kMaxRepetitions, false);
    // As a drill answers them (a proposed drill's, from its records): checked to read as text and pair_with.
    const auto hanzi = item.text("hanzi", false);
    const auto pair_hanzi = item.text("pair_hanzi", false);
    if (!item.ok()) return std::unexpected(item.error());
    d.items.push_back(
        {*text, pair_with.value_or(""), static_cast<int>(repetitions.value_or(1)), hanzi.value_or(""), pair_hanzi.value_or("")});
  }
  return d;
}

}  // namespace

ApiResponse RecordsHandlers::list_drills(const auth::Session& session, const ApiRequest&) {
  std::lock_guard lock(mutex());
  auto list = store().list_drills(is_teacher(session) ? session.user.id : 0);
  if (!list) return records_error(list.error());
  json out = json::array();
  for (const records::Drill& d : *list) out.push_back(drill_json(d));
  return private_json(200, {{"drills", std::move(out)}});
}

ApiResponse RecordsHandlers::create_drill(const auth::Session& session, const ApiRequest& req) {
  auto drill = read_body(req, new_drill);
  if (!drill) return drill.error();
  std::lock_guard lock(mutex());
  auto made =
      audited(audit_as(session, req, "create", "drill"), id_of, [&] { return store().add_drill(*drill, session.user.id, now_s()); });
  if (!made) return made.error();
  return created(fmt::format("/api/v1/drills/{}", made->id), {{"drill", drill_json(*made)}});
}

ApiResponse RecordsHandlers::drill(const auth::Session& session, const ApiRequest& req) {
  return with_drill(session, req, [](const records::Drill& drill) { return private_json(200, {{"drill", drill_json(drill)}}); });
}

ApiResponse RecordsHandlers::replace_drill(const auth::Session& session, const ApiRequest& req) {
  auto replacement = read_body(req, new_drill);
  if (!replacement) return replacement.error();
  return with_drill(session, req, [&](const records::Drill& drill) {
    auto updated = audited(audit_as(session, req, "update", "drill"), drill.id,
                           [&] { return store().replace_drill(drill.id, *replacement, now_s()); });
    if (!updated) return updated.error();
    return private_json(200, {{"drill", drill_json(*updated)}});
  });
}

// DELETE /drills/{id}: 409 while an assignment names it.
ApiResponse RecordsHandlers::delete_drill(const auth::Session& session, const ApiRequest& req) {
  return with_drill(session, req, [&](const records::Drill& drill) {
    auto done = audited(audit_as(session, req, "delete", "drill"), drill.id, [&] { return store().delete_drill(drill.id); });
    if (!done) return done.error();
    return no_content();
  });
}

}  // namespace fayin::api
