#pragma once
// What records.cpp, error_records.cpp and drills.cpp share: errors as values, field checks (UTF-8 text, calendar
// dates, texts through the front end) and the statement helpers; a transaction is store::in_transaction with
// store_failure. Internal to fayin_records.
#include <sqlite3.h>

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "records/records.hpp"
#include "store/database.hpp"
#include "store/transaction.hpp"
#include "text/field_text.hpp"

namespace fayin::records::detail {

inline RecordsError bad_input(std::string message) { return {RecordsError::Kind::bad_input, std::move(message)}; }
inline RecordsError not_found(std::string message) { return {RecordsError::Kind::not_found, std::move(message)}; }
inline RecordsError conflict(std::string message) { return {RecordsError::Kind::conflict, std::move(message)}; }
inline RecordsError store_failure(const store::StoreError& e) { return {RecordsError::Kind::failure, e.message}; }

inline Result<void> as_records(const std::expected<void, store::StoreError>& done) {
  if (done) return {};
  return std::unexpected(store_failure(done.error()));
}

Result<store::Statement> prepare(store::Database& db, std::string_view sql);
// Steps a statement that yields no rows (or whose rows are not needed) to its end.
Result<void> run(store::Statement& stmt);
// Steps once: true when a row is available.
Result<bool> step(store::Statement& stmt);

// Every row of stmt, each made by read(stmt) (which returns Result<T>).
template <typename T, typename Read>
Result<std::vector<T>> rows(store::Statement& stmt, Read&& read) {
  std::vector<T> out;
  while (true) {
    auto row = step(stmt);
    if (!row) return std::unexpected(row.error());
    if (!*row) return out;
    Result<T> item = read(stmt);
    if (!item) return std::unexpected(item.error());
    out.push_back(std::move(*item));
  }
}

// store::Statement binds and reads text only; audio is a BLOB (a STRICT BLOB column refuses TEXT), so the
// statements that store or read a WAV (error_records.cpp, attempts.cpp) use SQLite directly.
struct Finalizer {
  void operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }
};
using RawStatement = std::unique_ptr<sqlite3_stmt, Finalizer>;

// The connection's last SQLite error as a failure naming the store.
RecordsError sqlite_failure(store::Database& db);
Result<RawStatement> prepare_raw(store::Database& db, std::string_view sql);
// The BLOB of column of the row stmt stands on ("" for NULL).
std::string blob_column(sqlite3_stmt* stmt, int column);

// Turns on PRAGMA secure_delete for the connection (it stays on): content that is deleted or overwritten is
// zeroed in its page instead of lingering in free space, so an erased child's bytes leave the file.
Result<void> secure_delete(store::Database& db);
// PRAGMA wal_checkpoint(TRUNCATE): copies the WAL into the database and empties it, so that no older copy of
// a page stays in the -wal file. failure when a reader kept it from completing.
Result<void> truncate_wal(store::Database& db);

// How a text field may look.
struct TextRule {
  std::size_t min_code_points = 0;
  std::size_t max_code_points = 0;
  bool multi_line = false;  // newline and tab allowed (notes); other control characters never are
};

// Valid UTF-8 without control characters, within the rule's length in code points; the message names field:
// "pseudonym: 1-64 characters are required", "notes: 4100 characters, at most 4000 are allowed".
Result<void> check_text(std::string_view field, std::string_view value, const TextRule& rule);

// "YYYY-MM-DD" of a real day (2024-02-29 yes, 2023-02-29 no).
bool is_calendar_date(std::string_view date);
// The items of a comma-separated list ("3,5", as group_concat() writes it; "" has none), as views into list.
std::vector<std::string_view> split_list(std::string_view list);

// A calendar date no later than today (UTC of now_s) when not_after_today, no earlier otherwise.
Result<void> check_date(std::string_view field, std::string_view date, std::int64_t now_s, bool not_after_today);

// A text through the front end (pinyin with marks or numbers, or Hanzi), tone-numbered: "zhi1 shi4", as
// text::tone_numbered_field() reads it, at most kMaxTextLength bytes as given and as tone-numbered.
using ParsedText = text::FieldText;
Result<ParsedText> parse_field(std::string_view field, std::string_view text);

// Readers shared by the files (error_records.cpp, drills.cpp) and child_data (records.cpp). where_order is the
// statement's tail with ?1 for id: "WHERE a.child_id = ?1 ORDER BY a.id".
Result<std::vector<ErrorRecord>> query_records(store::Database& db, std::string_view where_order, std::int64_t id);
Result<std::vector<Assignment>> query_assignments(store::Database& db, std::string_view where_order, std::int64_t id);
Result<std::vector<Drill>> query_drills(store::Database& db, std::string_view where_order, std::int64_t id);
// The plays of every assignment of the child, by id.
Result<std::vector<Play>> query_plays(store::Database& db, std::int64_t child_id);
// The spoken attempts of the child, by id (attempts.cpp).
Result<std::vector<SpokenAttempt>> query_child_attempts(store::Database& db, std::int64_t child_id);

}  // namespace fayin::records::detail
