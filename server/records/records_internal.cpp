// The helpers records_internal.hpp declares: statements, pragmas, and the checks every field goes through.
#include "records/records_internal.hpp"

#include <algorithm>
#include <cstdio>

#include "text/field_text.hpp"
#include "text/utf8.hpp"

namespace fayin::records::detail {
namespace {

// C0 and C1 controls and DEL: they change how a line prints (and have no place in a name or a note).
bool is_control(char32_t c) { return c < 0x20 || (c >= 0x7f && c < 0xa0); }

bool is_leap(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

int days_in_month(int year, int month) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return month == 2 && is_leap(year) ? 29 : kDays[month - 1];
}

std::string quoted(std::string_view date) {
  // Dates in messages are cut: a field holding a megabyte should not come back whole in the answer.
  constexpr std::size_t kShown = 16;
  if (date.size() <= kShown) return "'" + std::string(date) + "'";
  return "'" + std::string(date.substr(0, kShown)) + "...'";
}

}  // namespace

RecordsError sqlite_failure(store::Database& db) {
  return RecordsError{RecordsError::Kind::failure, "store: " + db.name() + ": " + sqlite3_errmsg(db.handle())};
}

Result<RawStatement> prepare_raw(store::Database& db, std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db.handle(), sql.data(), static_cast<int>(sql.size()), &stmt, nullptr) != SQLITE_OK)
    return std::unexpected(sqlite_failure(db));
  return RawStatement(stmt);
}

std::string blob_column(sqlite3_stmt* stmt, int column) {
  const auto* data = static_cast<const char*>(sqlite3_column_blob(stmt, column));
  const int size = sqlite3_column_bytes(stmt, column);
  return std::string(data ? data : "", static_cast<std::size_t>(size));
}

Result<store::Statement> prepare(store::Database& db, std::string_view sql) {
  auto stmt = db.prepare(sql);
  if (!stmt) return std::unexpected(store_failure(stmt.error()));
  return std::move(*stmt);
}

Result<void> run(store::Statement& stmt) { return as_records(stmt.run()); }

Result<bool> step(store::Statement& stmt) {
  auto row = stmt.step();
  if (!row) return std::unexpected(store_failure(row.error()));
  return *row;
}

Result<void> secure_delete(store::Database& db) { return as_records(db.exec("PRAGMA secure_delete = ON")); }

Result<void> truncate_wal(store::Database& db) {
  auto stmt = prepare(db, "PRAGMA wal_checkpoint(TRUNCATE)");
  if (!stmt) return std::unexpected(stmt.error());
  auto row = step(*stmt);
  if (!row) return std::unexpected(row.error());
  // One row: busy (1 when a reader or writer kept the checkpoint from completing), WAL frames, frames copied.
  if (*row && stmt->integer(0) != 0)
    return std::unexpected(RecordsError{RecordsError::Kind::failure, "store: " + db.name() + ": the WAL could not be checkpointed (busy)"});
  return {};
}

Result<void> check_text(std::string_view field, std::string_view value, const TextRule& rule) {
  const std::string name(field);
  const auto decoded = text::decode_utf8(value);
  if (!decoded) return std::unexpected(bad_input(name + ": invalid UTF-8 at byte " + std::to_string(decoded.error() + 1)));
  for (const text::CodePoint& cp : *decoded) {
    const bool allowed = rule.multi_line && (cp.value == '\n' || cp.value == '\t');
    if (is_control(cp.value) && !allowed)
      return std::unexpected(bad_input(name + ": control character at byte " + std::to_string(cp.byte_offset + 1)));
  }
  const std::size_t n = decoded->size();
  const std::string range = std::to_string(rule.min_code_points) + "-" + std::to_string(rule.max_code_points);
  if (n == 0 && rule.min_code_points > 0) return std::unexpected(bad_input(name + ": " + range + " characters are required"));
  if (n < rule.min_code_points)
    return std::unexpected(bad_input(name + ": " + std::to_string(n) + " characters, " + range + " are required"));
  if (n > rule.max_code_points)
    return std::unexpected(
        bad_input(name + ": " + std::to_string(n) + " characters, at most " + std::to_string(rule.max_code_points) + " are allowed"));
  const bool blank = std::all_of(decoded->begin(), decoded->end(), [](const text::CodePoint& cp) {
    return cp.value == ' ' || cp.value == '\n' || cp.value == '\t' || cp.value == 0x3000;
  });
  if (blank && n > 0 && rule.min_code_points > 0) return std::unexpected(bad_input(name + ": only white space"));
  return {};
}

bool is_calendar_date(std::string_view date) {
  if (date.size() != 10 || date[4] != '-' || date[7] != '-') return false;
  for (std::size_t i : {0, 1, 2, 3, 5, 6, 8, 9})
    if (date[i] < '0' || date[i] > '9') return false;
  const auto digits = [&](std::size_t at, std::size_t n) {
    int v = 0;
    for (std::size_t i = at; i < at + n; ++i) v = v * 10 + (date[i] - '0');
    return v;
  };
  const int year = digits(0, 4), month = digits(5, 2), day = digits(8, 2);
  return year >= 1 && month >= 1 && month <= 12 && day >= 1 && day <= days_in_month(year, month);
}

Result<void> check_date(std::string_view field, std::string_view date, std::int64_t now_s, bool not_after_today) {
  const std::string name(field);
  if (!is_calendar_date(date)) return std::unexpected(bad_input(name + ": " + quoted(date) + " is not a calendar date YYYY-MM-DD"));
  const std::string today = utc_date(now_s);
  // Fixed-width dates compare as strings.
  if (not_after_today && date > std::string_view(today))
    return std::unexpected(bad_input(name + ": " + std::string(date) + " is after today (" + today + ")"));
  if (!not_after_today && date < std::string_view(today))
    return std::unexpected(bad_input(name + ": " + std::string(date) + " is before today (" + today + ")"));
  return {};
}

std::vector<std::string_view> split_list(std::string_view list) {
  std::vector<std::string_view> items;
  while (!list.empty()) {
    const std::size_t comma = list.find(',');
    items.push_back(list.substr(0, comma));
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return items;
}

Result<ParsedText> parse_field(std::string_view field, std::string_view input) {
  auto parsed = text::tone_numbered_field(field, input, kMaxTextLength);
  if (!parsed) return std::unexpected(bad_input(std::move(parsed.error())));
  return std::move(*parsed);
}

}  // namespace fayin::records::detail

namespace fayin::records {

std::string utc_date(std::int64_t unix_s) {
  // Howard Hinnant's civil_from_days (days since 1970-01-01 to proleptic Gregorian y-m-d).
  std::int64_t z = (unix_s >= 0 ? unix_s : unix_s - 86399) / 86400 + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  const std::int64_t day = doy - (153 * mp + 2) / 5 + 1;
  const std::int64_t month = mp < 10 ? mp + 3 : mp - 9;
  const std::int64_t year = yoe + era * 400 + (month <= 2 ? 1 : 0);
  char buf[80];  // room for any year a 64-bit time gives
  std::snprintf(buf, sizeof buf, "%04lld-%02lld-%02lld", static_cast<long long>(year), static_cast<long long>(month),
                static_cast<long long>(day));
  return buf;
}

}  // namespace fayin::records
