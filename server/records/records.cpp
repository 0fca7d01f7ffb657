// Children: creation (with the child's user, in one transaction), reading, teachers, changes, the export of
// everything about one child and its complete erasure. Error records and audio are in error_records.cpp,
// drills, assignments and plays in drills.cpp, the WAV check in wav.cpp.
#include "records/records.hpp"

#include <algorithm>
#include <charconv>

#include "records/records_internal.hpp"

namespace fayin::records {
namespace {

using detail::bad_input;
using detail::not_found;

constexpr detail::TextRule kPseudonymRule{1, kMaxPseudonymLength, false};
constexpr detail::TextRule kNotesRule{0, kMaxNotesLength, true};

// The columns read_child() expects, of children c joined with users u; teacher ids as an ascending comma list.
constexpr std::string_view kChildSelect =
    "SELECT c.user_id, u.name, c.pseudonym, c.birth_year, c.hearing, c.notes, c.consent_given_by, c.consent_date,"
    " c.consent_recorded_by, c.consent_recorded_s, u.disabled, c.created_s,"
    " (SELECT group_concat(teacher_user_id) FROM"
    "   (SELECT teacher_user_id FROM child_teachers WHERE child_id = c.user_id ORDER BY teacher_user_id))"
    " FROM children c JOIN users u ON u.id = c.user_id ";

std::vector<std::int64_t> parse_ids(std::string_view list) {
  std::vector<std::int64_t> ids;
  for (const std::string_view part : detail::split_list(list)) {
    std::int64_t id = 0;
    std::from_chars(part.data(), part.data() + part.size(), id);
    ids.push_back(id);
  }
  return ids;
}

Result<Child> read_child(const store::Statement& row) {
  Child c;
  c.id = row.integer(0);
  c.login_name = row.text(1);
  c.pseudonym = row.text(2);
  c.birth_year = static_cast<int>(row.integer(3));
  const std::string hearing = row.text(4);
  const auto parsed = parse_hearing(hearing);
  if (!parsed)
    return std::unexpected(
        RecordsError{RecordsError::Kind::failure, "store: child " + std::to_string(c.id) + " has an unknown hearing '" + hearing + "'"});
  c.hearing = *parsed;
  c.notes = row.text(5);
  c.consent = Consent{row.text(6), row.text(7), row.integer(8), row.integer(9)};
  c.disabled = row.integer(10) != 0;
  c.created_s = row.integer(11);
  c.teacher_ids = parse_ids(row.text(12));
  return c;
}

Result<std::vector<Child>> query_children(store::Database& db, std::string_view where_order, std::int64_t id) {
  auto stmt = detail::prepare(db, std::string(kChildSelect) + std::string(where_order));
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, id);  // a statement without ?1 ignores it
  return detail::rows<Child>(*stmt, read_child);
}

Result<void> check_birth_year(int year) {
  if (year >= kMinBirthYear && year <= kMaxBirthYear) return {};
  return std::unexpected(
      bad_input("birth_year: " + std::to_string(year) + " is not " + std::to_string(kMinBirthYear) + "-" + std::to_string(kMaxBirthYear)));
}

Result<void> check_hearing(Hearing h) {
  if (!to_string(h).empty()) return {};
  return std::unexpected(bad_input("hearing: unknown value " + std::to_string(static_cast<int>(h))));
}

// Sorted, without repeats; each id must be an enabled teacher (checked in the transaction that stores them).
std::vector<std::int64_t> normalized(std::vector<std::int64_t> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

Result<void> store_teachers(store::Database& db, std::int64_t child_id, const std::vector<std::int64_t>& teacher_ids) {
  auto teacher = detail::prepare(db, "SELECT role = 'teacher' AND disabled = 0 FROM users WHERE id = ?1");
  if (!teacher) return std::unexpected(teacher.error());
  auto clear = detail::prepare(db, "DELETE FROM child_teachers WHERE child_id = ?1");
  if (!clear) return std::unexpected(clear.error());
  if (auto ok = detail::run(clear->bind(1, child_id)); !ok) return ok;
  auto insert = detail::prepare(db, "INSERT INTO child_teachers (child_id, teacher_user_id) VALUES (?1, ?2)");
  if (!insert) return std::unexpected(insert.error());
  for (const std::int64_t id : teacher_ids) {
    teacher->reset();
    auto row = detail::step(teacher->bind(1, id));
    if (!row) return std::unexpected(row.error());
    if (!*row || teacher->integer(0) == 0)
      return std::unexpected(bad_input("teacher_ids: " + std::to_string(id) + " is not an enabled teacher"));
    insert->reset();
    if (auto ok = detail::run(insert->bind(1, child_id).bind(2, id)); !ok) return ok;
  }
  return {};
}

// A fresh id for the child's user. users has no AUTOINCREMENT, so SQLite would give an erased child's id to
// the next user; the audit log still names that id, so the new id lies above every user id it names too.
// The login name is "child-<id>"; should a staff user already be called so, the next id is taken.
Result<std::int64_t> new_child_id(store::Database& db) {
  auto top = detail::prepare(db,
                             "SELECT max(coalesce((SELECT max(id) FROM users), 0),"
                             " coalesce((SELECT max(object_id) FROM audit_log WHERE object_kind IN ('user', 'child')), 0),"
                             " coalesce((SELECT max(actor_user_id) FROM audit_log), 0)) + 1");
  if (!top) return std::unexpected(top.error());
  auto row = detail::step(*top);
  if (!row) return std::unexpected(row.error());
  std::int64_t id = top->integer(0);
  auto taken = detail::prepare(db, "SELECT 1 FROM users WHERE name = ?1");
  if (!taken) return std::unexpected(taken.error());
  while (true) {
    taken->reset();
    const std::string name = "child-" + std::to_string(id);
    auto found = detail::step(taken->bind(1, std::string_view(name)));
    if (!found) return std::unexpected(found.error());
    if (!*found) return id;
    ++id;
  }
}

}  // namespace

std::string_view to_string(Hearing h) {
  switch (h) {
    case Hearing::none: return "none";
    case Hearing::hearing_aid: return "hearing_aid";
    case Hearing::cochlear_implant: return "cochlear_implant";
    case Hearing::bimodal: return "bimodal";
  }
  return "";
}

std::optional<Hearing> parse_hearing(std::string_view s) {
  for (Hearing h : {Hearing::none, Hearing::hearing_aid, Hearing::cochlear_implant, Hearing::bimodal})
    if (s == to_string(h)) return h;
  return std::nullopt;
}

Result<Child> Records::add_child(const NewChild& child, std::int64_t actor_user_id, std::int64_t now_s) {
  if (auto ok = detail::check_text("pseudonym", child.pseudonym, kPseudonymRule); !ok) return std::unexpected(ok.error());
  if (auto ok = check_birth_year(child.birth_year); !ok) return std::unexpected(ok.error());
  if (auto ok = check_hearing(child.hearing); !ok) return std::unexpected(ok.error());
  if (auto ok = detail::check_text("notes", child.notes, kNotesRule); !ok) return std::unexpected(ok.error());
  if (child.consent_given_by != "parent" && child.consent_given_by != "guardian")
    return std::unexpected(bad_input("consent.given_by: use 'parent' or 'guardian'"));
  if (auto ok = detail::check_date("consent.date", child.consent_date, now_s, true); !ok) return std::unexpected(ok.error());
  if (actor_user_id < 0) return std::unexpected(bad_input("actor: " + std::to_string(actor_user_id) + " is not a user id"));
  const std::vector<std::int64_t> teachers = normalized(child.teacher_ids);

  std::int64_t id = 0;
  auto done = store::in_transaction(db_, detail::store_failure, [&]() -> Result<void> {
    auto fresh = new_child_id(db_);
    if (!fresh) return std::unexpected(fresh.error());
    id = *fresh;
    auto user = detail::prepare(db_, "INSERT INTO users (id, name, role, created_s) VALUES (?1, ?2, 'child', ?3)");
    if (!user) return std::unexpected(user.error());
    const std::string name = "child-" + std::to_string(id);
    if (auto ok = detail::run(user->bind(1, id).bind(2, std::string_view(name)).bind(3, now_s)); !ok) return ok;
    auto insert = detail::prepare(db_,
                                  "INSERT INTO children (user_id, pseudonym, birth_year, hearing, notes, consent_given_by, consent_date,"
                                  " consent_recorded_by, consent_recorded_s, created_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?9)");
    if (!insert) return std::unexpected(insert.error());
    insert->bind(1, id).bind(2, std::string_view(child.pseudonym)).bind(3, child.birth_year).bind(4, to_string(child.hearing));
    insert->bind(5, std::string_view(child.notes)).bind(6, std::string_view(child.consent_given_by));
    insert->bind(7, std::string_view(child.consent_date)).bind(8, actor_user_id).bind(9, now_s);
    if (auto ok = detail::run(*insert); !ok) return ok;
    return store_teachers(db_, id, teachers);
  });
  if (!done) return std::unexpected(done.error());
  return this->child(id);
}

Result<Child> Records::child(std::int64_t child_id) {
  auto found = query_children(db_, "WHERE c.user_id = ?1", child_id);
  if (!found) return std::unexpected(found.error());
  if (found->empty()) return std::unexpected(not_found("child " + std::to_string(child_id) + " not found"));
  return std::move(found->front());
}

Result<std::vector<Child>> Records::list_children(std::int64_t teacher_id) {
  if (teacher_id == 0) return query_children(db_, "ORDER BY c.user_id", 0);
  return query_children(db_,
                        "WHERE c.user_id IN (SELECT child_id FROM child_teachers WHERE teacher_user_id = ?1)"
                        " ORDER BY c.user_id",
                        teacher_id);
}

Result<bool> Records::is_teacher_of(std::int64_t teacher_id, std::int64_t child_id) {
  auto stmt = detail::prepare(db_, "SELECT 1 FROM child_teachers WHERE child_id = ?1 AND teacher_user_id = ?2");
  if (!stmt) return std::unexpected(stmt.error());
  return detail::step(stmt->bind(1, child_id).bind(2, teacher_id));
}

Result<Child> Records::update_child(std::int64_t child_id, const ChildPatch& patch) {
  if (patch.pseudonym)
    if (auto ok = detail::check_text("pseudonym", *patch.pseudonym, kPseudonymRule); !ok) return std::unexpected(ok.error());
  if (patch.birth_year)
    if (auto ok = check_birth_year(*patch.birth_year); !ok) return std::unexpected(ok.error());
  if (patch.hearing)
    if (auto ok = check_hearing(*patch.hearing); !ok) return std::unexpected(ok.error());
  if (patch.notes)
    if (auto ok = detail::check_text("notes", *patch.notes, kNotesRule); !ok) return std::unexpected(ok.error());
  if (auto current = child(child_id); !current) return std::unexpected(current.error());
  // The old pseudonym and notes are overwritten, not left in the page's free space.
  if (auto ok = detail::secure_delete(db_); !ok) return std::unexpected(ok.error());

  auto done = store::in_transaction(db_, detail::store_failure, [&]() -> Result<void> {
    // Each present field its own statement: the column names are fixed here, the values bound.
    const auto set = [&](std::string_view column, auto bind) -> Result<void> {
      auto stmt = detail::prepare(db_, "UPDATE children SET " + std::string(column) + " = ?2 WHERE user_id = ?1");
      if (!stmt) return std::unexpected(stmt.error());
      stmt->bind(1, child_id);
      bind(*stmt);
      return detail::run(*stmt);
    };
    if (patch.pseudonym)
      if (auto ok = set("pseudonym", [&](store::Statement& s) { s.bind(2, std::string_view(*patch.pseudonym)); }); !ok) return ok;
    if (patch.birth_year)
      if (auto ok = set("birth_year", [&](store::Statement& s) { s.bind(2, *patch.birth_year); }); !ok) return ok;
    if (patch.hearing)
      if (auto ok = set("hearing", [&](store::Statement& s) { s.bind(2, to_string(*patch.hearing)); }); !ok) return ok;
    if (patch.notes)
      if (auto ok = set("notes", [&](store::Statement& s) { s.bind(2, std::string_view(*patch.notes)); }); !ok) return ok;
    if (patch.teacher_ids) return store_teachers(db_, child_id, normalized(*patch.teacher_ids));
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return child(child_id);
}

Result<void> Records::erase_child(std::int64_t child_id) {
  if (auto found = child(child_id); !found) return std::unexpected(found.error());
  if (auto ok = detail::secure_delete(db_); !ok) return ok;
  auto done = store::in_transaction(db_, detail::store_failure, [&]() -> Result<void> {
    // The audit log keeps its entries (ids only), but not the addresses of the child's devices: the entries it
    // was the actor of lose theirs (the one update its trigger allows, schema/009).
    auto blank = detail::prepare(db_, "UPDATE audit_log SET address = '' WHERE actor_user_id = ?1 AND address <> ''");
    if (!blank) return std::unexpected(blank.error());
    if (auto ok = detail::run(blank->bind(1, child_id)); !ok) return ok;
    // One row: ON DELETE CASCADE takes the child, its teachers, records, audio, spoken attempts, assignments, plays, sessions
    // and codes with it (schema/004 and 005).
    auto erase = detail::prepare(db_, "DELETE FROM users WHERE id = ?1 AND role = 'child'");
    if (!erase) return std::unexpected(erase.error());
    return detail::run(erase->bind(1, child_id));
  });
  if (!done) return done;
  // The erase has happened: a WAL still held by a reader (past the busy timeout) is emptied by a later
  // truncate_wal() (the server's hourly retention pass), so it is not this call's failure.
  (void)detail::truncate_wal(db_);
  return {};
}

Result<ChildData> Records::child_data(std::int64_t child_id) {
  ChildData data;
  // One transaction, so that the export is one consistent snapshot.
  auto done = store::in_transaction(db_, detail::store_failure, [&]() -> Result<void> {
    auto found = child(child_id);
    if (!found) return std::unexpected(found.error());
    data.child = std::move(*found);
    auto records = list_records(child_id);
    if (!records) return std::unexpected(records.error());
    data.records = std::move(*records);
    auto assignments = detail::query_assignments(db_, "WHERE a.child_id = ?1 ORDER BY a.id", child_id);
    if (!assignments) return std::unexpected(assignments.error());
    data.assignments = std::move(*assignments);
    auto drills = detail::query_drills(db_, "WHERE d.id IN (SELECT drill_id FROM assignments WHERE child_id = ?1) ORDER BY d.id", child_id);
    if (!drills) return std::unexpected(drills.error());
    data.drills = std::move(*drills);
    auto plays = detail::query_plays(db_, child_id);
    if (!plays) return std::unexpected(plays.error());
    data.plays = std::move(*plays);
    auto attempts = detail::query_child_attempts(db_, child_id);
    if (!attempts) return std::unexpected(attempts.error());
    data.attempts = std::move(*attempts);
    return {};
  });
  if (!done) return std::unexpected(done.error());
  return data;
}

}  // namespace fayin::records
