#pragma once
// Drives RoomHub::tick() on a thread of its own (the hub has no clock of its own to wait on): idle and
// owner-gone closes, presence held back by its 4/s limit. No Beast.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "rooms/room_hub.hpp"

namespace fayin::rooms {

// Presence is held back at most this much beyond its 250 ms interval; a close is this late at most.
inline constexpr std::chrono::milliseconds kTickInterval{50};

class RoomTicker {
 public:
  explicit RoomTicker(RoomHub& hub, std::chrono::milliseconds interval = kTickInterval);
  // Calls tick every interval instead (the frame stream's session check, serve_command.cpp).
  RoomTicker(std::function<void()> tick, std::chrono::milliseconds interval);
  ~RoomTicker();  // stop()
  RoomTicker(const RoomTicker&) = delete;
  RoomTicker& operator=(const RoomTicker&) = delete;

  // Wakes the thread and joins it; later calls do nothing.
  void stop();

 private:
  const std::function<void()> tick_;
  const std::chrono::milliseconds interval_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::once_flag joined_;
  std::thread thread_;
};

}  // namespace fayin::rooms
