// The paper's §2 analysis of error records under /api/v1 (docs/records.md): one child's, a group's of the caller's
// children, and the drill proposed from a child's errors. The analysis runs after the lock is released.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "api/json_fields.hpp"
#include "api/records_handlers.hpp"
#include "api/records_json.hpp"
#include "text/tone_marks.hpp"
#include "text/utf8.hpp"

namespace fayin::api {
namespace {

using nlohmann::json;

// The paper's §5 practice from a child's own errors: the pairs it confuses most, compared side by side, then
// the texts it gets wrong most that no chosen pair already shows, each with the Hanzi its records typed it in (when
// they typed it one way only, records::analyse), so that the drill saved from it keeps them. Named for its first item,
// tone-marked after its Hanzi ("Proposed: 知 zhī / 资 zī"; tone marks only where that would pass the name's 100
// code points, cut with an ellipsis where even those would), and for no child: a saved drill outlives an erased child (docs/records.md),
// and the report that lists it names no device sign-in.
records::NewDrill proposed_drill(const records::Analysis& a) {
  records::NewDrill d;
  d.source = "proposed";
  std::set<std::string> paired;
  for (const records::PairCount& p : a.confusable_pairs) {
    if (d.items.size() == static_cast<std::size_t>(kProposedPairs)) break;
    d.items.push_back({p.a, p.b, kProposedPairRepetitions, p.a_hanzi, p.b_hanzi});
    paired.insert(p.a);
    paired.insert(p.b);
  }
  int singles = 0;
  for (const records::TextRate& t : a.fallible_texts) {
    if (singles == kProposedTexts) break;
    if (paired.contains(t.text)) continue;
    d.items.push_back({t.text, "", kProposedTextRepetitions, t.hanzi, ""});
    ++singles;
  }
  if (d.items.empty()) {
    d.name = "Proposed";
    return d;
  }
  const records::DrillItem& item = d.items.front();
  const auto named = [&item](auto readable) {
    std::string first = readable(item.text, item.hanzi);
    if (!item.pair_with.empty()) first += " / " + readable(item.pair_with, item.pair_hanzi);
    return fmt::format("Proposed: {}", first);
  };
  // With the Hanzi ("Proposed: 知道 zhī dào / 资道 zī dào") where it fits the name's limit, else tone marks only.
  d.name = named([](const std::string& t, const std::string& hanzi) { return text::readable_text(t, hanzi); });
  if (text::utf8_code_points(d.name) > records::kMaxDrillNameLength)
    d.name = named([](const std::string& t, const std::string&) { return text::tone_marked_text(t); });
  if (text::utf8_code_points(d.name) > records::kMaxDrillNameLength) {  // the first kMaxDrillNameLength - 1, then an ellipsis
    std::size_t kept = 0, end = 0;
    while (end < d.name.size() && !(text::is_utf8_lead(d.name[end]) && ++kept == records::kMaxDrillNameLength)) ++end;
    d.name.resize(end);
    d.name += "…";
  }
  return d;
}

// ?children=1,2,3: positive ids, each once, at most kMaxAnalysisChildren; nullopt when absent.
std::expected<std::optional<std::vector<std::int64_t>>, ApiResponse> children_query(const ApiRequest& req) {
  const auto it = req.query.find("children");
  if (it == req.query.end()) return std::nullopt;
  const auto bad = [] {
    return std::unexpected(http::error_response(
        400, "bad_query", fmt::format("children: 1-{} child ids (integers) separated by commas are expected", kMaxAnalysisChildren)));
  };
  std::vector<std::int64_t> ids;
  std::string_view rest = it->second;
  while (true) {
    const auto comma = rest.find(',');
    std::int64_t id = 0;
    if (!parse_integer(rest.substr(0, comma), id) || id < 1) return bad();
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    if (ids.size() > kMaxAnalysisChildren) return bad();
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return ids;
}

}  // namespace

ApiResponse RecordsHandlers::child_analysis(const auth::Session& session, const ApiRequest& req) {
  auto attempts = child_attempts(session, req);
  if (!attempts) return attempts.error();
  return private_json(200, analysis_json(records::analyse(attempts->second)));
}

// GET /analysis?children=1,2: the caller's children as one group (an admin's: all children).
ApiResponse RecordsHandlers::group_analysis(const auth::Session& session, const ApiRequest& req) {
  auto wanted = children_query(req);
  if (!wanted) return wanted.error();
  auto group = group_attempts(session, req, *wanted);
  if (!group) return group.error();
  json out = analysis_json(records::analyse(group->second));
  out["children"] = group->first;
  return private_json(200, out);
}

// GET /children/{id}/proposed-drill: not stored; POST it to /drills to keep it. 422 no_errors for a child
// without an error recorded, since there is nothing to practise from.
ApiResponse RecordsHandlers::proposed(const auth::Session& session, const ApiRequest& req) {
  auto attempts = child_attempts(session, req);
  if (!attempts) return attempts.error();
  const records::Analysis analysis = records::analyse(attempts->second);
  if (analysis.errors == 0)
    return http::error_response(
        422, "no_errors",
        fmt::format("child {}: no error recorded in {} attempts; nothing to propose", attempts->first.id, analysis.attempts));
  return private_json(200, {{"drill", new_drill_json(proposed_drill(analysis))}});
}

// Under the lock: the ids of the group (those wanted, each reachable, or all the caller's children) and their
// attempts, the analysis of each audited.
std::expected<std::pair<std::vector<std::int64_t>, std::vector<records::Attempt>>, ApiResponse> RecordsHandlers::group_attempts(
    const auth::Session& session, const ApiRequest& req, const std::optional<std::vector<std::int64_t>>& wanted) {
  std::lock_guard lock(mutex());
  std::vector<std::int64_t> ids;
  if (wanted) {
    for (std::int64_t id : *wanted) {
      auto child = reachable_child_id(session, id);
      if (!child) return std::unexpected(child.error());
      ids.push_back(id);
    }
  } else {
    auto list = store().list_children(is_teacher(session) ? session.user.id : 0);
    if (!list) return std::unexpected(records_error(list.error()));
    for (const records::Child& c : *list) ids.push_back(c.id);
  }
  std::vector<records::Attempt> attempts;
  for (std::int64_t id : ids) {
    auto list = store().list_records(id);
    if (!list) return std::unexpected(records_error(list.error()));
    for (records::Attempt& a : attempts_of(*list)) attempts.push_back(std::move(a));
  }
  if (!audit_reads(session, req, "analysis", ids)) return std::unexpected(audit_refused());
  return std::pair{std::move(ids), std::move(attempts)};
}

}  // namespace fayin::api
