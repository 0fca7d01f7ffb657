#include "api/retention.hpp"

#include <spdlog/spdlog.h>

#include "api/route_helpers.hpp"
#include "auth/accounts.hpp"
#include "records/records.hpp"

namespace fayin::api {

void purge_retained(store::Database& db, std::mutex& db_mutex, int audio_retention_days, std::int64_t now_s) {
  constexpr std::int64_t kDay_s = 24 * 60 * 60;
  std::lock_guard lock(db_mutex);
  if (audio_retention_days == 0) {
    spdlog::info("event=retention_purge what=audio deleted=0 retention_days=0 (audio is kept)");
  } else {
    const std::int64_t cutoff_s = now_s - audio_retention_days * kDay_s;
    if (auto deleted = records::Records(db).purge_audio_before(cutoff_s); deleted)
      spdlog::info("event=retention_purge what=audio deleted={} retention_days={} cutoff_s={}", *deleted, audio_retention_days, cutoff_s);
    else
      spdlog::error("event=retention_failed what=audio error=\"{}\"", deleted.error().message);
  }
  // An erase or a purge whose WAL truncation met a reader left old pages in the WAL: empty it now.
  if (auto emptied = records::Records(db).truncate_wal(); !emptied)
    spdlog::warn("event=retention_failed what=wal_truncate error=\"{}\"", emptied.error().message);
  if (auto deleted = auth::Accounts(db).purge_expired(now_s); deleted)
    spdlog::info("event=retention_purge what=sessions_codes_failures deleted={}", *deleted);
  else
    spdlog::error("event=retention_failed what=sessions_codes_failures error=\"{}\"", deleted.error().message);
}

RetentionTimer::RetentionTimer(store::Database& db, std::mutex& db_mutex, int audio_retention_days)
    : db_(db), db_mutex_(db_mutex), audio_retention_days_(audio_retention_days) {
  purge_retained(db_, db_mutex_, audio_retention_days_, now_s());
  thread_ = std::thread([this] { run(); });
}

RetentionTimer::~RetentionTimer() { stop(); }

void RetentionTimer::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  std::call_once(joined_, [this] { thread_.join(); });
}

void RetentionTimer::run() {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, kRetentionInterval, [this] { return stopping_; })) {
    lock.unlock();
    purge_retained(db_, db_mutex_, audio_retention_days_, now_s());
    lock.lock();
  }
}

}  // namespace fayin::api
