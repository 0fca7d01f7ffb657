// A child's spoken attempts (record and compare, schema/011_attempts.sql): the WAV the child's device recorded of
// a drill item, checked and stored; listed and played back for the teacher; turned into an error record with a
// copy of the audio in one step.
#include <fmt/format.h>
#include <sqlite3.h>

#include "audio/wav.hpp"
#include "records/records.hpp"
#include "records/records_internal.hpp"

namespace fayin::records {
namespace {

using detail::bad_input;
using detail::not_found;

constexpr std::string_view kAttemptSelect =
    "SELECT id, child_id, coalesce(assignment_id, 0), item, text, bytes, duration_ms, created_s, coalesce(record_id, 0), hanzi"
    " FROM attempts ";

Result<SpokenAttempt> read_attempt(const store::Statement& row) {
  SpokenAttempt a;
  a.id = row.integer(0);
  a.child_id = row.integer(1);
  a.assignment_id = row.integer(2);
  a.item = static_cast<int>(row.integer(3));
  a.text = row.text(4);
  a.bytes = row.integer(5);
  a.duration_ms = static_cast<int>(row.integer(6));
  a.created_s = row.integer(7);
  a.record_id = row.integer(8);
  a.hanzi = row.text(9);
  return a;
}

Result<std::vector<SpokenAttempt>> query_attempts(store::Database& db, std::string_view where_order, std::int64_t a, std::int64_t b = 0) {
  auto stmt = detail::prepare(db, std::string(kAttemptSelect) + std::string(where_order));
  if (!stmt) return std::unexpected(stmt.error());
  stmt->bind(1, a).bind(2, b);
  return detail::rows<SpokenAttempt>(*stmt, read_attempt);
}

// What the child was to say: the item's text, or the one it is paired with.
struct ItemText {
  std::string text;   // tone-numbered
  std::string hanzi;  // as typed, when it had Hanzi
};

Result<ItemText> item_text(const Drill& drill, int item, int which) {
  if (item < 0 || static_cast<std::size_t>(item) >= drill.items.size())
    return std::unexpected(bad_input(fmt::format("item: {} is not 0-{} (the drill's items)", item, drill.items.size() - 1)));
  const DrillItem& it = drill.items[static_cast<std::size_t>(item)];
  if (which == 0) return ItemText{it.text, it.hanzi};
  if (which != 1) return std::unexpected(bad_input(fmt::format("which: {} is not 0 (the item's text) or 1 (its pair's)", which)));
  if (it.pair_with.empty()) return std::unexpected(bad_input(fmt::format("which: item {} is a single text, not a pair", item)));
  return ItemText{it.pair_with, it.pair_hanzi};
}

}  // namespace

Result<int> check_attempt_wav(std::string_view bytes) {
  auto wav = audio::parse_wav(bytes, kMaxAudioBytes);
  if (!wav) return std::unexpected(bad_input("audio: " + wav.error()));
  const auto& f = wav->format;
  const auto frames = static_cast<std::int64_t>(wav->data.size() / static_cast<std::size_t>(f.block_align_bytes));
  const std::int64_t ms = frames * 1000 / f.sample_rate_hz;
  if (ms < kMinAttemptDuration_ms || ms > kMaxAttemptDuration_ms)
    return std::unexpected(
        bad_input(fmt::format("audio: {:.2f} s long; an attempt is {:.2f}-{:.2f} s", static_cast<double>(frames) / f.sample_rate_hz,
                              kMinAttemptDuration_ms / 1000.0, kMaxAttemptDuration_ms / 1000.0)));
  return static_cast<int>(ms);
}

Result<SpokenAttempt> Records::add_attempt(std::int64_t child_id, std::int64_t assignment_id, int item, int which, std::string_view wav,
                                           std::int64_t now_s) {
  auto duration_ms = check_attempt_wav(wav);
  if (!duration_ms) return std::unexpected(duration_ms.error());
  auto given = assignment(child_id, assignment_id);
  if (!given) return std::unexpected(given.error());
  auto of = drill(given->drill_id);
  if (!of) return std::unexpected(of.error());
  auto text = item_text(*of, item, which);
  if (!text) return std::unexpected(text.error());

  auto insert = detail::prepare_raw(db_,
                                    "INSERT INTO attempts (child_id, assignment_id, item, text, wav, bytes, duration_ms, created_s, hanzi)"
                                    " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9) RETURNING id");
  if (!insert) return std::unexpected(insert.error());
  sqlite3_stmt* s = insert->get();
  sqlite3_bind_int64(s, 1, child_id);
  sqlite3_bind_int64(s, 2, assignment_id);
  sqlite3_bind_int(s, 3, item);
  sqlite3_bind_text(s, 4, text->text.data(), static_cast<int>(text->text.size()), SQLITE_STATIC);
  sqlite3_bind_blob64(s, 5, wav.data(), wav.size(), SQLITE_STATIC);
  sqlite3_bind_int64(s, 6, static_cast<sqlite3_int64>(wav.size()));
  sqlite3_bind_int(s, 7, *duration_ms);
  sqlite3_bind_int64(s, 8, now_s);
  sqlite3_bind_text(s, 9, text->hanzi.data(), static_cast<int>(text->hanzi.size()), SQLITE_STATIC);
  if (sqlite3_step(s) != SQLITE_ROW) return std::unexpected(detail::sqlite_failure(db_));
  const std::int64_t id = sqlite3_column_int64(s, 0);
  if (sqlite3_step(s) != SQLITE_DONE) return std::unexpected(detail::sqlite_failure(db_));
  return attempt(child_id, id);
}

Result<std::vector<SpokenAttempt>> Records::list_attempts(std::int64_t child_id) {
  if (auto found = child(child_id); !found) return std::unexpected(found.error());
  return query_attempts(db_, "WHERE child_id = ?1 ORDER BY id DESC", child_id);
}

Result<SpokenAttempt> Records::attempt(std::int64_t child_id, std::int64_t attempt_id) {
  auto found = query_attempts(db_, "WHERE child_id = ?1 AND id = ?2", child_id, attempt_id);
  if (!found) return std::unexpected(found.error());
  if (found->empty()) return std::unexpected(not_found(fmt::format("attempt {} of child {} not found", attempt_id, child_id)));
  return std::move(found->front());
}

Result<std::string> Records::attempt_audio(std::int64_t child_id, std::int64_t attempt_id) {
  auto stmt = detail::prepare_raw(db_, "SELECT wav FROM attempts WHERE id = ?1 AND child_id = ?2");
  if (!stmt) return std::unexpected(stmt.error());
  sqlite3_bind_int64(stmt->get(), 1, attempt_id);
  sqlite3_bind_int64(stmt->get(), 2, child_id);
  const int rc = sqlite3_step(stmt->get());
  if (rc == SQLITE_DONE) return std::unexpected(not_found(fmt::format("attempt {} of child {} not found", attempt_id, child_id)));
  if (rc != SQLITE_ROW) return std::unexpected(detail::sqlite_failure(db_));
  return detail::blob_column(stmt->get(), 0);
}

Result<void> Records::delete_attempt(std::int64_t child_id, std::int64_t attempt_id) {
  if (auto found = attempt(child_id, attempt_id); !found) return std::unexpected(found.error());
  if (auto ok = detail::secure_delete(db_); !ok) return ok;
  auto erase = detail::prepare(db_, "DELETE FROM attempts WHERE id = ?1 AND child_id = ?2");
  if (!erase) return std::unexpected(erase.error());
  return detail::run(erase->bind(1, attempt_id).bind(2, child_id));
}

Result<ErrorRecord> Records::record_attempt(std::int64_t child_id, std::int64_t attempt_id, std::string_view produced,
                                            std::string_view note, std::int64_t actor_user_id, std::int64_t now_s) {
  auto said = attempt(child_id, attempt_id);
  if (!said) return std::unexpected(said.error());
  if (said->record_id != 0)
    return std::unexpected(detail::conflict(fmt::format("attempt {}: record {} was made of it already", attempt_id, said->record_id)));
  auto wav = attempt_audio(child_id, attempt_id);
  if (!wav) return std::unexpected(wav.error());
  const NewRecord wanted{said->text, std::string(produced), utc_date(said->created_s), std::string(note)};
  auto made = add_record(child_id, wanted, actor_user_id, now_s);
  if (!made) return std::unexpected(made.error());
  // The target is the attempt's text, so its Hanzi are the attempt's: the numbers are read again, the characters not.
  auto typed = detail::prepare(db_, "UPDATE error_records SET target_hanzi = ?1 WHERE id = ?2 AND child_id = ?3");
  if (!typed) return std::unexpected(typed.error());
  if (auto ok = detail::run(typed->bind(1, std::string_view(said->hanzi)).bind(2, made->id).bind(3, child_id)); !ok)
    return std::unexpected(ok.error());
  auto with_audio = set_audio(child_id, made->id, *wav, now_s);
  if (!with_audio) return std::unexpected(with_audio.error());
  auto link = detail::prepare(db_, "UPDATE attempts SET record_id = ?1 WHERE id = ?2 AND child_id = ?3");
  if (!link) return std::unexpected(link.error());
  if (auto ok = detail::run(link->bind(1, made->id).bind(2, attempt_id).bind(3, child_id)); !ok) return std::unexpected(ok.error());
  return with_audio;
}

namespace detail {

Result<std::vector<SpokenAttempt>> query_child_attempts(store::Database& db, std::int64_t child_id) {
  return query_attempts(db, "WHERE child_id = ?1 ORDER BY id", child_id);
}

}  // namespace detail

}  // namespace fayin::records
