#pragma once
// The shared state of the WebSocket viewers (Beast's chat-multi shared_state): the clip cache they play
// from, the metrics they count into, their limits, and the set of open viewers so that a shutdown can close
// each with a close frame. No Beast here.
#include <chrono>
#include <cstddef>
#include <memory>
#include <mutex>
#include <unordered_map>

#include "http/metrics.hpp"
#include "stream/clip_cache.hpp"

namespace fayin::ws {

struct ViewerLimits {
  std::size_t message_bytes = 64 * 1024;    // largest control message a viewer may send
  std::size_t max_queued_frames = 8;        // deltas waiting to be written; more are dropped
  std::chrono::milliseconds max_lag{3000};  // a write pending this long closes the viewer
  std::chrono::seconds handshake_timeout{10};
  std::chrono::seconds idle_timeout{60};  // no traffic at all (pings included)
};

// What the hub needs of a session.
class Viewer {
 public:
  virtual ~Viewer() = default;
  // Sends a close frame (1001 going away) and ends the session; callable from any thread.
  virtual void shut_down() = 0;
};

class StreamHub {
 public:
  StreamHub(stream::ClipCache& cache, http::Metrics& metrics, ViewerLimits limits) : cache_(cache), metrics_(metrics), limits_(limits) {}

  stream::ClipCache& cache() { return cache_; }
  http::Metrics& metrics() { return metrics_; }
  const ViewerLimits& limits() const { return limits_; }

  // False once close_all() has begun (checked under the same lock): the viewer must close.
  bool join(Viewer* viewer, std::weak_ptr<Viewer> handle);
  void leave(Viewer* viewer);
  // Every open viewer closes with a close frame; new ones are refused from now on.
  void close_all();
  bool closing() const;
  std::size_t size() const;

 private:
  stream::ClipCache& cache_;
  http::Metrics& metrics_;
  const ViewerLimits limits_;
  mutable std::mutex mutex_;
  std::unordered_map<Viewer*, std::weak_ptr<Viewer>> viewers_;
  bool closing_ = false;
};

}  // namespace fayin::ws
