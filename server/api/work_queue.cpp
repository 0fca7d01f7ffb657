#include "api/work_queue.hpp"

#include <spdlog/spdlog.h>

#include <exception>

namespace fayin::api {

WorkQueue::WorkQueue(std::size_t threads, std::size_t max_pending) : max_pending_(max_pending) {
  for (std::size_t i = 0; i < std::max<std::size_t>(1, threads); ++i) threads_.emplace_back([this] { work(); });
}

WorkQueue::~WorkQueue() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  ready_.notify_all();
  for (std::thread& t : threads_) t.join();
}

bool WorkQueue::post(std::function<void()> job) { return push(std::move(job), false); }

bool WorkQueue::post_first(std::function<void()> job) { return push(std::move(job), true); }

bool WorkQueue::push(std::function<void()> job, bool first) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || jobs_.size() >= max_pending_) return false;
    if (first)
      jobs_.push_front(std::move(job));
    else
      jobs_.push_back(std::move(job));
  }
  ready_.notify_one();
  return true;
}

void WorkQueue::drop_pending() {
  std::deque<std::function<void()>> dropped;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    dropped.swap(jobs_);
  }
  ready_.notify_all();
}

void WorkQueue::work() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    try {
      job();
    } catch (const std::exception& e) { spdlog::error("work queue: job threw: {}", e.what()); }
  }
}

}  // namespace fayin::api
