#pragma once
// Retention (docs/records.md): attempt audio stored more than N days ago is deleted, the records themselves
// stay; the same pass deletes expired sessions, child codes and sign-in failures older than their window.
// At start and then every kRetentionInterval, on a thread of its own so that no network thread waits for it.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "store/database.hpp"

namespace fayin::api {

inline constexpr int kDefaultAudioRetentionDays = 365;
inline constexpr int kMaxAudioRetentionDays = 36500;  // a century; 0 keeps audio forever
inline constexpr std::chrono::hours kRetentionInterval{1};

// One pass at now_s under db_mutex: audio stored before now_s - audio_retention_days days (none when 0),
// then the expired sign-in rows. Logs one line for each, with how many rows went.
void purge_retained(store::Database& db, std::mutex& db_mutex, int audio_retention_days, std::int64_t now_s);

// Runs purge_retained() once before the constructor returns, then every kRetentionInterval until stop().
class RetentionTimer {
 public:
  RetentionTimer(store::Database& db, std::mutex& db_mutex, int audio_retention_days);
  ~RetentionTimer();  // stop()
  RetentionTimer(const RetentionTimer&) = delete;
  RetentionTimer& operator=(const RetentionTimer&) = delete;

  // Wakes the thread and joins it: at once, or when a pass under way has finished. Later calls do nothing.
  void stop();

 private:
  void run();

  // The thread, and what stop() tells it.
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::once_flag joined_;
  std::thread thread_;
  // What each pass purges.
  store::Database& db_;
  std::mutex& db_mutex_;
  const int audio_retention_days_;
};

}  // namespace fayin::api
