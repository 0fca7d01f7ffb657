#pragma once
// The shared state of the WebSocket viewers (Beast's chat-multi shared_state): the clip cache they play
// from, the metrics they count into, their limits, and the set of open viewers so that a shutdown can close
// each with a close frame, or each whose sign-in session has ended with 4403. No Beast here.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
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

// The close code of a viewer whose sign-in session ended (signed out, revoked, expired, the user disabled), as
// the rooms' live channel closes its members (rooms/room_hub.hpp kCloseForbidden).
inline constexpr std::uint16_t kCloseSessionEnded = 4403;

// The sign-in session a viewer was admitted with: checked again every few seconds (check_sessions).
struct AdmittedSession {
  std::int64_t session_id = 0;
  std::string session_hash;
};

// What the hub needs of a session.
class Viewer {
 public:
  virtual ~Viewer() = default;
  // Sends a close frame (1001 going away) and ends the session; callable from any thread.
  virtual void shut_down() = 0;
  // Sends a close frame (kCloseSessionEnded) and ends the session; callable from any thread.
  virtual void end_session() = 0;
};

class StreamHub {
 public:
  StreamHub(stream::ClipCache& cache, http::Metrics& metrics, ViewerLimits limits) : cache_(cache), metrics_(metrics), limits_(limits) {}

  stream::ClipCache& cache() { return cache_; }
  http::Metrics& metrics() { return metrics_; }
  const ViewerLimits& limits() const { return limits_; }

  // False once close_all() has begun (checked under the same lock): the viewer must close. session: the one
  // it was admitted with (empty for a viewer admitted without one: never checked).
  bool join(Viewer* viewer, std::weak_ptr<Viewer> handle, AdmittedSession session = {});
  void leave(Viewer* viewer);
  // Every open viewer closes with a close frame; new ones are refused from now on.
  void close_all();
  bool closing() const;
  std::size_t size() const;
  // Asks alive, outside the lock and once per session, whether each viewer's session still lives, and ends
  // the viewers of those that do not. Returns how many it ended. A throwing alive ends nobody.
  std::size_t check_sessions(const std::function<bool(const AdmittedSession&)>& alive);

 private:
  stream::ClipCache& cache_;
  http::Metrics& metrics_;
  const ViewerLimits limits_;
  mutable std::mutex mutex_;
  struct Entry {
    std::weak_ptr<Viewer> handle;
    AdmittedSession session;
  };
  std::unordered_map<Viewer*, Entry> viewers_;
  bool closing_ = false;
};

}  // namespace fayin::ws
