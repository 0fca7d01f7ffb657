// Drills (named lists of texts or pairs of texts, each repeated), their assignment to children, and the plays
// a child's player logs against an assignment.
#include "records/records.hpp"
#include "records/records_internal.hpp"

namespace fayin::records {
namespace {

using detail::bad_input;
using detail::not_found;

constexpr detail::TextRule kDrillNameRule{1, kMaxDrillNameLength, false};

constexpr std::string_view kDrillSelect = "SELECT d.id, d.name, d.source, d.created_by, d.created_s, d.updated_s FROM drills d ";

// Plays and distinct items played count only items the drill still has (replace_drill may shorten it).
constexpr std::string_view kAssignmentSelect =
    "SELECT a.id, a.child_id, a.drill_id, d.name, a.due_date, a.assigned_by, a.assigned_s, a.completed_s,"
    " (SELECT count(*) FROM plays p WHERE p.assignment_id = a.id AND p.event = 'play'),"
    " (SELECT count(DISTINCT p.item) FROM plays p WHERE p.assignment_id = a.id AND p.event = 'play'"
    "   AND p.item < (SELECT count(*) FROM drill_items i WHERE i.drill_id = a.drill_id)),"
    " (SELECT count(*) FROM drill_items i WHERE i.drill_id = a.drill_id)"
    " FROM assignments a JOIN drills d ON d.id = a.drill_id ";

Result<Assignment> read_assignment(const store::Statement& row) {
  Assignment a;
  a.id = row.integer(0);
  a.child_id = row.integer(1);
  a.drill_id = row.integer(2);
  a.drill_name = row.text(3);
  a.due_date = row.text(4);
  a.assigned_by = row.integer(5);
  a.assigned_s = row.integer(6);
  a.completed_s = row.integer(7);
  a.plays = static_cast<int>(row.integer(8));
  a.items_played = static_cast<int>(row.integer(9));
  a.item_count = static_cast<int>(row.integer(10));
  return a;
}

Result<Play> read_play(const store::Statement& row) {
  return Play{row.integer(0), row.integer(1), static_cast<int>(row.integer(2)),
              row.text(3) == "complete" ? PlayEvent::complete : PlayEvent::play, row.integer(4)};
}

std::string_view to_string(PlayEvent e) { return e == PlayEvent::complete ? "complete" : "play"; }

// The Hanzi an item gives for one of its texts (DrillItem::hanzi, pair_hanzi) when it gives them, checked: typed in
// Hanzi (a syllable read from one) and read as the text it is given for; else the Hanzi the text was typed in.
Result<std::string> given_hanzi(const std::string& field, std::string_view given, detail::ParsedText& text) {
  if (given.empty()) return std::move(text.hanzi);
  auto parsed = detail::parse_field(field, given);
  if (!parsed) return std::unexpected(parsed.error());
  if (parsed->hanzi.empty()) return std::unexpected(bad_input(field + ": '" + std::string(given) + "' has no Hanzi"));
  if (parsed->tone_numbered != text.tone_numbered)
    return std::unexpected(
        bad_input(field + ": '" + parsed->hanzi + "' reads as '" + parsed->tone_numbered + "', not as '" + text.tone_numbered + "'"));
  return std::move(parsed->hanzi);
}

// The drill as it will be stored: every text tone-numbered, or the first field that is wrong.
Result<NewDrill> checked(const NewDrill& drill) {
  if (auto ok = detail::check_text("name", drill.name, kDrillNameRule); !ok) return std::unexpected(ok.error());
  if (drill.source != "hand" && drill.source != "library" && drill.source != "proposed")
    return std::unexpected(bad_input("source: use 'hand', 'library' or 'proposed'"));
  const std::size_t n = drill.items.size();
  if (n == 0) return std::unexpected(bad_input("items: 1-" + std::to_string(kMaxDrillItems) + " are required"));
  if (n > kMaxDrillItems)
    return std::unexpected(bad_input("items: " + std::to_string(n) + " given, at most " + std::to_string(kMaxDrillItems) + " are allowed"));
  NewDrill out{drill.name, drill.source, {}};
  for (std::size_t i = 0; i < n; ++i) {
    const DrillItem& item = drill.items[i];
    const std::string field = "items[" + std::to_string(i) + "]";
    auto text = detail::parse_field(field + ".text", item.text);
    if (!text) return std::unexpected(text.error());
    detail::ParsedText pair;
    if (!item.pair_with.empty()) {
      auto parsed = detail::parse_field(field + ".pair_with", item.pair_with);
      if (!parsed) return std::unexpected(parsed.error());
      pair = std::move(*parsed);
    }
    if (item.repetitions < 1 || item.repetitions > kMaxRepetitions)
      return std::unexpected(
          bad_input(field + ".repetitions: " + std::to_string(item.repetitions) + " is not 1-" + std::to_string(kMaxRepetitions)));
    auto hanzi = given_hanzi(field + ".hanzi", item.hanzi, *text);
    if (!hanzi) return std::unexpected(hanzi.error());
    if (item.pair_with.empty() && !item.pair_hanzi.empty())
      return std::unexpected(bad_input(field + ".pair_hanzi: the item is a single text, with no pair_with"));
    auto pair_hanzi = given_hanzi(field + ".pair_hanzi", item.pair_hanzi, pair);
    if (!pair_hanzi) return std::unexpected(pair_hanzi.error());
    out.items.push_back(DrillItem{std::move(text->tone_numbered), std::move(pair.tone_numbered), item.repetitions, std::move(*hanzi),
                                  std::move(*pair_hanzi)});
  }
  return out;
}

Result<void> store_items(store::Database& db, std::int64_t drill_id, const std::vector<DrillItem>& items) {
  auto clear = detail::prepare(db, "DELETE FROM drill_items WHERE drill_id = ?1");
  if (!clear) return std::unexpected(clear.error());
  if (auto ok = detail::run(clear->bind(1, drill_id)); !ok) return ok;
  auto insert = detail::prepare(db,
                                "INSERT INTO drill_items (drill_id, position, text, pair_with, repetitions, hanzi, pair_hanzi)"
                                " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  if (!insert) return std::unexpected(insert.error());
  for (std::size_t i = 0; i < items.size(); ++i) {
    insert->reset();
    insert->bind(1, drill_id).bind(2, static_cast<std::int64_t>(i)).bind(3, std::string_view(items[i].text));
    insert->bind(4, std::string_view(items[i].pair_with)).bind(5, items[i].repetitions);
    insert->bind(6, std::string_view(items[i].hanzi)).bind(7, std::string_view(items[i].pair_hanzi));
    if (auto ok = detail::run(*insert); !ok) return ok;
  }
  return {};
}

}  // namespace

namespace detail {

Result<std::vector<Drill>> query_drills(store::Database& db, std::string_view where_order, std::int64_t id) {
  auto stmt = prepare(db, std::string(kDrillSelect) + std::string(where_order));
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, id);
  auto drills = rows<Drill>(*stmt, [](const store::Statement& row) -> Result<Drill> {
    return Drill{row.integer(0), row.text(1), row.text(2), row.integer(3), row.integer(4), row.integer(5), {}};
  });
  if (!drills) return std::unexpected(drills.error());
  auto items = prepare(db, "SELECT text, pair_with, repetitions, hanzi, pair_hanzi FROM drill_items WHERE drill_id = ?1 ORDER BY position");
  if (!items) return std::unexpected(items.error());
  for (Drill& d : *drills) {
    items->reset();
    auto read = rows<DrillItem>(items->bind(1, d.id), [](const store::Statement& row) -> Result<DrillItem> {
      return DrillItem{row.text(0), row.text(1), static_cast<int>(row.integer(2)), row.text(3), row.text(4)};
    });
    if (!read) return std::unexpected(read.error());
    d.items = std::move(*read);
  }
  return drills;
}

Result<std::vector<Assignment>> query_assignments(store::Database& db, std::string_view where_order, std::int64_t id) {
  auto stmt = prepare(db, std::string(kAssignmentSelect) + std::string(where_order));
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, id);
  return rows<Assignment>(*stmt, read_assignment);
}

Result<std::vector<Play>> query_plays(store::Database& db, std::int64_t child_id) {
  auto stmt = prepare(db,
                      "SELECT p.id, p.assignment_id, p.item, p.event, p.at_s FROM plays p"
                      " JOIN assignments a ON a.id = p.assignment_id WHERE a.child_id = ?1 ORDER BY p.id");
  if (!stmt) return std::unexpected(stmt.error());
  return rows<Play>(stmt->bind(1, child_id), read_play);
}

}  // namespace detail

Result<Drill> Records::add_drill(const NewDrill& drill, std::int64_t actor_user_id, std::int64_t now_s) {
  auto valid = checked(drill);
  if (!valid) return std::unexpected(valid.error());
  if (actor_user_id < 0) return std::unexpected(bad_input("actor: " + std::to_string(actor_user_id) + " is not a user id"));
  std::int64_t id = 0;
  auto done = store::in_transaction(db_, detail::store_failure, [&]() -> Result<void> {
    auto insert = detail::prepare(
        db_, "INSERT INTO drills (name, source, created_by, created_s, updated_s) VALUES (?1, ?2, ?3, ?4, ?4) RETURNING id");
    if (!insert) return std::unexpected(insert.error());
    insert->bind(1, std::string_view(valid->name)).bind(2, std::string_view(valid->source)).bind(3, actor_user_id);
    auto row = detail::step(insert->bind(4, now_s));
    if (!row) return std::unexpected(row.error());
    id = insert->integer(0);
    if (auto ok = detail::run(*insert); !ok) return ok;
    return store_items(db_, id, valid->items);
  });
  if (!done) return std::unexpected(done.error());
  return this->drill(id);
}

Result<Drill> Records::drill(std::int64_t drill_id) {
  auto found = detail::query_drills(db_, "WHERE d.id = ?1", drill_id);
  if (!found) return std::unexpected(found.error());
  if (found->empty()) return std::unexpected(not_found("drill " + std::to_string(drill_id) + " not found"));
  return std::move(found->front());
}

Result<std::vector<Drill>> Records::list_drills(std::int64_t created_by) {
  if (created_by == 0) return detail::query_drills(db_, "ORDER BY d.id", 0);
  return detail::query_drills(db_, "WHERE d.created_by = ?1 ORDER BY d.id", created_by);
}

Result<Drill> Records::replace_drill(std::int64_t drill_id, const NewDrill& drill, std::int64_t now_s) {
  auto valid = checked(drill);
  if (!valid) return std::unexpected(valid.error());
  if (auto found = this->drill(drill_id); !found) return std::unexpected(found.error());
  auto done = store::in_transaction(db_, detail::store_failure, [&]() -> Result<void> {
    auto update = detail::prepare(db_, "UPDATE drills SET name = ?2, source = ?3, updated_s = ?4 WHERE id = ?1");
    if (!update) return std::unexpected(update.error());
    update->bind(1, drill_id).bind(2, std::string_view(valid->name)).bind(3, std::string_view(valid->source));
    if (auto ok = detail::run(update->bind(4, now_s)); !ok) return ok;
    return store_items(db_, drill_id, valid->items);
  });
  if (!done) return std::unexpected(done.error());
  return this->drill(drill_id);
}

Result<void> Records::delete_drill(std::int64_t drill_id) {
  if (auto found = drill(drill_id); !found) return std::unexpected(found.error());
  return store::in_transaction(db_, detail::store_failure, [&]() -> Result<void> {
    auto assigned = detail::prepare(db_, "SELECT count(*) FROM assignments WHERE drill_id = ?1");
    if (!assigned) return std::unexpected(assigned.error());
    auto row = detail::step(assigned->bind(1, drill_id));
    if (!row) return std::unexpected(row.error());
    if (const std::int64_t n = assigned->integer(0); n > 0)
      return std::unexpected(detail::conflict("drill " + std::to_string(drill_id) + " is assigned (" + std::to_string(n) +
                                              (n == 1 ? " assignment)" : " assignments)")));
    auto erase = detail::prepare(db_, "DELETE FROM drills WHERE id = ?1");
    if (!erase) return std::unexpected(erase.error());
    return detail::run(erase->bind(1, drill_id));
  });
}

Result<Assignment> Records::assign(std::int64_t child_id, std::int64_t drill_id, std::string_view due_date, std::int64_t actor_user_id,
                                   std::int64_t now_s) {
  if (auto ok = detail::check_date("due_date", due_date, now_s, false); !ok) return std::unexpected(ok.error());
  if (actor_user_id < 0) return std::unexpected(bad_input("actor: " + std::to_string(actor_user_id) + " is not a user id"));
  if (auto found = child(child_id); !found) return std::unexpected(found.error());
  // The drill comes in the request's body, not its path: a wrong one is a bad field, not a missing resource.
  if (auto found = drill(drill_id); !found) {
    if (found.error().kind != RecordsError::Kind::not_found) return std::unexpected(found.error());
    return std::unexpected(bad_input("drill_id: no drill " + std::to_string(drill_id)));
  }
  auto insert = detail::prepare(db_,
                                "INSERT INTO assignments (child_id, drill_id, due_date, assigned_by, assigned_s)"
                                " VALUES (?1, ?2, ?3, ?4, ?5) RETURNING id");
  if (!insert) return std::unexpected(insert.error());
  insert->bind(1, child_id).bind(2, drill_id).bind(3, due_date).bind(4, actor_user_id).bind(5, now_s);
  auto row = detail::step(*insert);
  if (!row) return std::unexpected(row.error());
  const std::int64_t id = insert->integer(0);
  if (auto ok = detail::run(*insert); !ok) return std::unexpected(ok.error());
  return assignment(child_id, id);
}

Result<std::vector<Assignment>> Records::list_assignments(std::int64_t child_id) {
  if (auto found = child(child_id); !found) return std::unexpected(found.error());
  return detail::query_assignments(db_, "WHERE a.child_id = ?1 ORDER BY a.due_date, a.id", child_id);
}

Result<Assignment> Records::assignment(std::int64_t child_id, std::int64_t assignment_id) {
  auto stmt = detail::prepare(db_, std::string(kAssignmentSelect) + "WHERE a.id = ?1 AND a.child_id = ?2");
  if (!stmt) return std::unexpected(stmt.error());
  auto found = detail::rows<Assignment>(stmt->bind(1, assignment_id).bind(2, child_id), read_assignment);
  if (!found) return std::unexpected(found.error());
  if (found->empty())
    return std::unexpected(
        not_found("assignment " + std::to_string(assignment_id) + " of child " + std::to_string(child_id) + " not found"));
  return std::move(found->front());
}

Result<void> Records::delete_assignment(std::int64_t child_id, std::int64_t assignment_id) {
  if (auto found = assignment(child_id, assignment_id); !found) return std::unexpected(found.error());
  auto erase = detail::prepare(db_, "DELETE FROM assignments WHERE id = ?1 AND child_id = ?2");
  if (!erase) return std::unexpected(erase.error());
  return detail::run(erase->bind(1, assignment_id).bind(2, child_id));
}

Result<Play> Records::log_play(std::int64_t child_id, std::int64_t assignment_id, PlayEvent event, int item, std::int64_t now_s) {
  if (event != PlayEvent::play && event != PlayEvent::complete)
    return std::unexpected(bad_input("event: unknown value " + std::to_string(static_cast<int>(event))));
  auto found = assignment(child_id, assignment_id);
  if (!found) return std::unexpected(found.error());
  if (event == PlayEvent::complete)
    item = -1;
  else if (item < 0 || item >= found->item_count)
    return std::unexpected(bad_input("item: " + std::to_string(item) + " is not 0-" + std::to_string(found->item_count - 1) +
                                     " (the drill has " + std::to_string(found->item_count) + " items)"));
  Play play{0, assignment_id, item, event, now_s};
  auto done = store::in_transaction(db_, detail::store_failure, [&]() -> Result<void> {
    auto insert = detail::prepare(db_, "INSERT INTO plays (assignment_id, item, event, at_s) VALUES (?1, ?2, ?3, ?4) RETURNING id");
    if (!insert) return std::unexpected(insert.error());
    auto row = detail::step(insert->bind(1, assignment_id).bind(2, item).bind(3, to_string(event)).bind(4, now_s));
    if (!row) return std::unexpected(row.error());
    play.id = insert->integer(0);
    if (auto ok = detail::run(*insert); !ok) return ok;
    if (event != PlayEvent::complete) return {};
    // Only the first completion counts as the drill's: later ones are logged as plays, the date stays.
    auto complete = detail::prepare(db_, "UPDATE assignments SET completed_s = ?2 WHERE id = ?1 AND completed_s = 0");
    if (!complete) return std::unexpected(complete.error());
    return detail::run(complete->bind(1, assignment_id).bind(2, now_s));
  });
  if (!done) return std::unexpected(done.error());
  return play;
}

}  // namespace fayin::records
