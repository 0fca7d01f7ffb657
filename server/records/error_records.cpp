// Error records of a child (target and produced through the text front end, kinds derived by analysis.hpp's
// error_kinds) and the attempt's audio: stored after check_wav, read back, purged by retention.
#include <sqlite3.h>

#include <charconv>
#include <memory>

#include "audio/wav.hpp"
#include "records/analysis.hpp"
#include "records/records.hpp"
#include "records/records_internal.hpp"

namespace fayin::records {
namespace {

using detail::bad_input;
using detail::not_found;
using detail::prepare_raw;
using detail::sqlite_failure;

constexpr detail::TextRule kNoteRule{0, kMaxNoteLength, true};

constexpr std::string_view kRecordSelect =
    "SELECT r.id, r.child_id, r.target, r.produced, r.kinds, r.date, r.note, r.recorded_by, r.created_s,"
    " coalesce(a.bytes, 0), coalesce(a.stored_s, 0), r.target_hanzi, r.produced_hanzi"
    " FROM error_records r LEFT JOIN record_audio a ON a.record_id = r.id ";

std::vector<std::string> split_kinds(std::string_view list) {
  const std::vector<std::string_view> items = detail::split_list(list);
  return {items.begin(), items.end()};
}

std::string join_kinds(const std::vector<std::string>& kinds) {
  std::string list;
  for (const std::string& k : kinds) list += (list.empty() ? "" : ",") + k;
  return list;
}

Result<ErrorRecord> read_record(const store::Statement& row) {
  ErrorRecord r;
  r.id = row.integer(0);
  r.child_id = row.integer(1);
  r.target = row.text(2);
  r.produced = row.text(3);
  r.kinds = split_kinds(row.text(4));
  r.date = row.text(5);
  r.note = row.text(6);
  r.recorded_by = row.integer(7);
  r.created_s = row.integer(8);
  r.audio_bytes = row.integer(9);
  r.audio_s = row.integer(10);
  r.target_hanzi = row.text(11);
  r.produced_hanzi = row.text(12);
  return r;
}

}  // namespace

Result<void> check_wav(std::string_view bytes) {
  if (auto wav = audio::parse_wav(bytes, kMaxAudioBytes); !wav) return std::unexpected(bad_input("audio: " + wav.error()));
  return {};
}

namespace detail {

Result<std::vector<ErrorRecord>> query_records(store::Database& db, std::string_view where_order, std::int64_t id) {
  auto stmt = prepare(db, std::string(kRecordSelect) + std::string(where_order));
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, id);
  return rows<ErrorRecord>(*stmt, read_record);
}

}  // namespace detail

namespace {

Result<ErrorRecord> record_of(store::Database& db, std::int64_t child_id, std::int64_t record_id) {
  auto stmt = detail::prepare(db, std::string(kRecordSelect) + "WHERE r.id = ?1 AND r.child_id = ?2");
  if (!stmt) return std::unexpected(stmt.error());
  auto found = detail::rows<ErrorRecord>(stmt->bind(1, record_id).bind(2, child_id), read_record);
  if (!found) return std::unexpected(found.error());
  if (found->empty())
    return std::unexpected(not_found("record " + std::to_string(record_id) + " of child " + std::to_string(child_id) + " not found"));
  return std::move(found->front());
}

}  // namespace

Result<ErrorRecord> Records::add_record(std::int64_t child_id, const NewRecord& record, std::int64_t actor_user_id, std::int64_t now_s) {
  auto target = detail::parse_field("target", record.target);
  if (!target) return std::unexpected(target.error());
  auto produced = detail::parse_field("produced", record.produced);
  if (!produced) return std::unexpected(produced.error());
  if (produced->syllables != target->syllables)
    return std::unexpected(
        bad_input("produced: " + std::to_string(produced->syllables) + " syllables, the target has " + std::to_string(target->syllables)));
  const std::string date = record.date.empty() ? utc_date(now_s) : record.date;
  if (auto ok = detail::check_date("date", date, now_s, true); !ok) return std::unexpected(ok.error());
  if (auto ok = detail::check_text("note", record.note, kNoteRule); !ok) return std::unexpected(ok.error());
  if (actor_user_id < 0) return std::unexpected(bad_input("actor: " + std::to_string(actor_user_id) + " is not a user id"));
  auto kinds = error_kinds(target->tone_numbered, produced->tone_numbered);
  if (!kinds) return std::unexpected(bad_input(kinds.error()));
  if (auto found = child(child_id); !found) return std::unexpected(found.error());

  auto insert = detail::prepare(db_,
                                "INSERT INTO error_records (child_id, target, produced, kinds, date, note, recorded_by,"
                                " created_s, target_hanzi, produced_hanzi) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)"
                                " RETURNING id");
  if (!insert) return std::unexpected(insert.error());
  const std::string kind_list = join_kinds(*kinds);
  insert->bind(1, child_id).bind(2, std::string_view(target->tone_numbered)).bind(3, std::string_view(produced->tone_numbered));
  insert->bind(4, std::string_view(kind_list)).bind(5, std::string_view(date)).bind(6, std::string_view(record.note));
  insert->bind(7, actor_user_id).bind(8, now_s);
  insert->bind(9, std::string_view(target->hanzi)).bind(10, std::string_view(produced->hanzi));
  auto row = detail::step(*insert);
  if (!row) return std::unexpected(row.error());
  const std::int64_t id = insert->integer(0);
  if (auto ok = detail::run(*insert); !ok) return std::unexpected(ok.error());
  return record_of(db_, child_id, id);
}

Result<ErrorRecord> Records::record(std::int64_t child_id, std::int64_t record_id) { return record_of(db_, child_id, record_id); }

Result<std::vector<ErrorRecord>> Records::list_records(std::int64_t child_id) {
  if (auto found = child(child_id); !found) return std::unexpected(found.error());
  return detail::query_records(db_, "WHERE r.child_id = ?1 ORDER BY r.date, r.id", child_id);
}

std::string record_cursor(const ErrorRecord& r) { return r.date + "." + std::to_string(r.id); }

Result<RecordCursor> parse_record_cursor(std::string_view text) {
  const auto refused = [&] {
    return std::unexpected(bad_input("before: '" + std::string(text.substr(0, 32)) +
                                     "' is not a cursor of this list (the `next` of a page: a date, a dot and a record id)"));
  };
  const std::size_t dot = text.find('.');
  if (dot == std::string_view::npos) return refused();
  RecordCursor cursor{std::string(text.substr(0, dot)), 0};
  const std::string_view id = text.substr(dot + 1);
  const auto [end, ec] = std::from_chars(id.data(), id.data() + id.size(), cursor.id);
  if (!detail::is_calendar_date(cursor.date) || ec != std::errc() || end != id.data() + id.size() || cursor.id < 1) return refused();
  return cursor;
}

Result<RecordPage> Records::record_page(std::int64_t child_id, std::size_t limit, const std::optional<RecordCursor>& before) {
  if (limit < 1 || limit > kMaxRecordPage)
    return std::unexpected(bad_input("limit: " + std::to_string(limit) + " is not 1-" + std::to_string(kMaxRecordPage)));
  if (auto found = child(child_id); !found) return std::unexpected(found.error());
  // A row-value comparison, so that SQLite starts the scan of error_records_by_child at the cursor rather than
  // skipping the newer records of every page before it; one more than asked says whether more follow.
  const std::string where = before ? "WHERE r.child_id = ?1 AND (r.date, r.id) < (?2, ?3) " : "WHERE r.child_id = ?1 ";
  auto stmt = detail::prepare(db_, std::string(kRecordSelect) + where + "ORDER BY r.date DESC, r.id DESC LIMIT ?4");
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, child_id).bind(4, static_cast<std::int64_t>(limit) + 1);
  if (before) stmt->bind(2, std::string_view(before->date)).bind(3, before->id);
  auto rows = detail::rows<ErrorRecord>(*stmt, read_record);
  if (!rows) return std::unexpected(rows.error());
  RecordPage page{std::move(*rows), false};
  if (page.records.size() > limit) {
    page.records.resize(limit);
    page.more = true;
  }
  return page;
}

Result<void> Records::delete_record(std::int64_t child_id, std::int64_t record_id) {
  if (auto found = record_of(db_, child_id, record_id); !found) return std::unexpected(found.error());
  if (auto ok = detail::secure_delete(db_); !ok) return ok;
  auto erase = detail::prepare(db_, "DELETE FROM error_records WHERE id = ?1 AND child_id = ?2");
  if (!erase) return std::unexpected(erase.error());
  if (auto ok = detail::run(erase->bind(1, record_id).bind(2, child_id)); !ok) return ok;
  (void)detail::truncate_wal(db_);  // the record's audio, as it was, leaves the WAL too (best effort)
  return {};
}

Result<void> Records::truncate_wal() { return detail::truncate_wal(db_); }

Result<ErrorRecord> Records::set_audio(std::int64_t child_id, std::int64_t record_id, std::string_view wav, std::int64_t now_s) {
  if (auto ok = check_wav(wav); !ok) return std::unexpected(ok.error());
  if (auto found = record_of(db_, child_id, record_id); !found) return std::unexpected(found.error());
  // Replacing audio frees the old one's pages: zeroed, not left readable.
  if (auto ok = detail::secure_delete(db_); !ok) return std::unexpected(ok.error());
  auto stmt = prepare_raw(db_,
                          "INSERT INTO record_audio (record_id, wav, bytes, stored_s) VALUES (?1, ?2, ?3, ?4)"
                          " ON CONFLICT (record_id) DO UPDATE SET wav = excluded.wav, bytes = excluded.bytes,"
                          " stored_s = excluded.stored_s");
  if (!stmt) return std::unexpected(stmt.error());
  sqlite3_bind_int64(stmt->get(), 1, record_id);
  sqlite3_bind_blob64(stmt->get(), 2, wav.data(), wav.size(), SQLITE_STATIC);
  sqlite3_bind_int64(stmt->get(), 3, static_cast<sqlite3_int64>(wav.size()));
  sqlite3_bind_int64(stmt->get(), 4, now_s);
  if (sqlite3_step(stmt->get()) != SQLITE_DONE) return std::unexpected(sqlite_failure(db_));
  return record_of(db_, child_id, record_id);
}

Result<std::string> Records::audio(std::int64_t child_id, std::int64_t record_id) {
  if (auto found = record_of(db_, child_id, record_id); !found) return std::unexpected(found.error());
  auto stmt = prepare_raw(db_, "SELECT wav FROM record_audio WHERE record_id = ?1");
  if (!stmt) return std::unexpected(stmt.error());
  sqlite3_bind_int64(stmt->get(), 1, record_id);
  const int rc = sqlite3_step(stmt->get());
  if (rc == SQLITE_DONE) return std::unexpected(not_found("record " + std::to_string(record_id) + " has no audio"));
  if (rc != SQLITE_ROW) return std::unexpected(sqlite_failure(db_));
  return detail::blob_column(stmt->get(), 0);
}

Result<int> Records::purge_audio_before(std::int64_t cutoff_s) {
  if (auto ok = detail::secure_delete(db_); !ok) return std::unexpected(ok.error());
  auto purge = detail::prepare(db_, "DELETE FROM record_audio WHERE stored_s < ?1");
  if (!purge) return std::unexpected(purge.error());
  if (auto ok = detail::run(purge->bind(1, cutoff_s)); !ok) return std::unexpected(ok.error());
  int purged = static_cast<int>(db_.changes());
  // A spoken attempt is its audio: it goes whole (an error record made of it keeps its own copy until then).
  auto attempts = detail::prepare(db_, "DELETE FROM attempts WHERE created_s < ?1");
  if (!attempts) return std::unexpected(attempts.error());
  if (auto ok = detail::run(attempts->bind(1, cutoff_s)); !ok) return std::unexpected(ok.error());
  purged += static_cast<int>(db_.changes());
  // The WAL still holds the audio's pages as they were before: empty it once something went (best effort, as in
  // erase_child: the deletion stands either way).
  if (purged > 0) (void)detail::truncate_wal(db_);
  return purged;
}

}  // namespace fayin::records
