#pragma once
// Threads that make clips, so that synthesis (espeak-ng, deformation, encoding: tens of ms) never runs on a
// network thread and a burst of requests queues instead of spawning threads. Bounded: a full queue is
// refused (the API answers 503) rather than growing without limit.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace fayin::api {

inline constexpr std::size_t kMaxPendingJobs = 64;

class WorkQueue {
 public:
  explicit WorkQueue(std::size_t threads, std::size_t max_pending = kMaxPendingJobs);
  ~WorkQueue();  // finishes the queued jobs, then joins
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  // False when the queue is full or shutting down: the job was not taken.
  bool post(std::function<void()> job);
  // The same, ahead of every job waiting (taken next): last posted, first run.
  bool post_first(std::function<void()> job);
  // Discards the jobs not yet started and takes no more (the server is stopping; their requests are
  // answered 500 by the HTTP layer when their Respond is dropped). Running jobs finish.
  void drop_pending();

 private:
  void work();
  bool push(std::function<void()> job, bool first);

  const std::size_t max_pending_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace fayin::api
