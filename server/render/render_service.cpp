#include "render/render_service.hpp"

#include <condition_variable>
#include <deque>
#include <future>
#include <mutex>
#include <thread>

#include <spdlog/spdlog.h>

#include "render/renderer.hpp"
#include "render/sheet.hpp"
#include "stream/clip.hpp"

namespace fayin::render {
namespace {

// A clip is shared before its last frame is made (stream::ClipMaker::start); a picture waits for them all.
RenderError frames_not_made(const stream::Clip& clip) {
  return RenderError{RenderError::Kind::failed, "clip " + clip.id + ": making its frames failed"};
}

}  // namespace

struct RenderService::State {
  struct Job {
    std::function<RenderResult(Renderer&)> work;
    std::function<void(RenderResult)> done;
  };

  std::size_t max_pending = kMaxPendingRenders;
  bool available = false;
  std::string unavailable_reason;  // written before the constructor returns, read-only after

  std::mutex mutex;
  std::condition_variable wake;
  std::deque<Job> queue;  // guarded by mutex
  bool stopping = false;  // guarded by mutex
  std::thread thread;

  // The render thread: owns the renderer (and so the EGL context) from creation to destruction. Nothing may
  // escape it (an exception leaving a std::thread ends the process): a job that throws is answered failed, a
  // callback that throws is logged; the outcome of the start is always set, so the constructor never hangs.
  void run(std::promise<std::string> started) {
    std::unique_ptr<Renderer> renderer;
    try {
      auto created = Renderer::create();
      if (!created) {
        started.set_value(created.error());
        return;
      }
      renderer = std::move(*created);
    } catch (const std::exception& e) {
      started.set_value(std::string("the renderer could not be created: ") + e.what());
      return;
    }
    // Once per service: the sheets it draws have empty label strips (the constructor returns on set_value).
    if (!renderer->labels_off_reason().empty()) spdlog::warn("event=sheet_labels_off reason=\"{}\"", renderer->labels_off_reason());
    started.set_value("");
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [&] { return stopping || !queue.empty(); });
        if (stopping) break;
        job = std::move(queue.front());
        queue.pop_front();
      }
      answer(job, draw(job, *renderer));
    }
    // stop() answers the queue itself; nothing is queued once stopping is set (submit checks it under the lock).
  }

  static RenderResult draw(Job& job, Renderer& renderer) {
    try {
      return job.work(renderer);
    } catch (const std::exception& e) {
      return std::unexpected(RenderError{RenderError::Kind::failed, std::string("render: ") + e.what()});
    }
  }

  static void answer(Job& job, RenderResult result) {
    try {
      job.done(std::move(result));
    } catch (const std::exception& e) { spdlog::error("event=render_callback_threw error=\"{}\"", e.what()); } catch (...) {
      spdlog::error("event=render_callback_threw");
    }
  }

  static RenderResult stopping_error() {
    return std::unexpected(RenderError{RenderError::Kind::unavailable, "rendering off: the render service is stopping"});
  }

  std::deque<Job> take_queue() {
    std::deque<Job> left;
    const std::lock_guard lock(mutex);
    left.swap(queue);
    return left;
  }

  // Sets the stop and answers what waits, outside the lock (a callback may ask for another render).
  void stop() {
    {
      const std::lock_guard lock(mutex);
      stopping = true;
    }
    wake.notify_one();
    for (Job& left : take_queue()) answer(left, stopping_error());
  }

  void submit(std::function<RenderResult(Renderer&)> work, std::function<void(RenderResult)>& done) {
    if (!available) {
      done(std::unexpected(RenderError{RenderError::Kind::unavailable, unavailable_reason}));
      return;
    }
    bool is_stopping = false;
    {
      const std::lock_guard lock(mutex);
      is_stopping = stopping;
      if (!stopping && queue.size() < max_pending) {
        queue.push_back({std::move(work), std::move(done)});
        wake.notify_one();
        return;
      }
    }
    if (is_stopping) return done(stopping_error());
    done(std::unexpected(
        RenderError{RenderError::Kind::busy, "render queue full (" + std::to_string(max_pending) + " waiting): try again later"}));
  }
};

RenderService::RenderService(Options options) : state_(std::make_unique<State>()) {
  state_->max_pending = options.max_pending;
  if (!options.enabled) {
    state_->unavailable_reason = "rendering off: switched off in the server's options";
    return;
  }
  std::promise<std::string> started;
  std::future<std::string> outcome = started.get_future();
  state_->thread = std::thread([state = state_.get(), p = std::move(started)]() mutable { state->run(std::move(p)); });
  const std::string error = outcome.get();
  state_->available = error.empty();
  if (!error.empty()) {
    state_->unavailable_reason = "rendering off: " + error;
    state_->thread.join();
  }
}

RenderService::~RenderService() {
  if (!state_->thread.joinable()) return;
  state_->stop();
  state_->thread.join();
}

void RenderService::stop() { state_->stop(); }

bool RenderService::available() const { return state_->available; }

const std::string& RenderService::unavailable_reason() const { return state_->unavailable_reason; }

void RenderService::frame_png(std::shared_ptr<const stream::Clip> clip, double t_s, View view, int width, int height,
                              std::function<void(RenderResult)> done) {
  if (!clip) {
    done(std::unexpected(RenderError{RenderError::Kind::bad_request, "clip: none given"}));
    return;
  }
  if (auto bad = check_frame_request(*clip, t_s, width, height)) {
    done(std::unexpected(std::move(*bad)));
    return;
  }
  state_->submit(
      [clip = std::move(clip), t_s, view, width, height](Renderer& r) -> RenderResult {
        if (!clip->wait_complete()) return std::unexpected(frames_not_made(*clip));
        return r.frame_png(*clip, t_s, view, width, height);
      },
      done);
}

void RenderService::sheet_png(std::shared_ptr<const stream::Clip> clip, std::function<void(RenderResult)> done) {
  sheet_png(std::move(clip), std::vector<View>(kDefaultSheetViews.begin(), kDefaultSheetViews.end()), std::move(done));
}

void RenderService::sheet_png(std::shared_ptr<const stream::Clip> clip, std::vector<View> views, std::function<void(RenderResult)> done) {
  if (!clip) {
    done(std::unexpected(RenderError{RenderError::Kind::bad_request, "clip: none given"}));
    return;
  }
  if (auto bad = check_sheet_request(*clip, views)) {
    done(std::unexpected(std::move(*bad)));
    return;
  }
  state_->submit(
      [clip = std::move(clip), views = std::move(views)](Renderer& r) -> RenderResult {
        if (!clip->wait_complete()) return std::unexpected(frames_not_made(*clip));
        return r.sheet_png(*clip, views);
      },
      done);
}

}  // namespace fayin::render
