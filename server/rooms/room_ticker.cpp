#include "rooms/room_ticker.hpp"

#include <spdlog/spdlog.h>

namespace fayin::rooms {

RoomTicker::RoomTicker(RoomHub& hub, std::chrono::milliseconds interval) : RoomTicker([&hub] { hub.tick(); }, interval) {}

RoomTicker::RoomTicker(std::function<void()> tick, std::chrono::milliseconds interval) : tick_(std::move(tick)), interval_(interval) {
  thread_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, interval_, [this] { return stopping_; })) {
      lock.unlock();
      try {
        tick_();
      } catch (const std::exception& e) {  // a listener's failure must not end the timers of every room
        spdlog::error("event=room_tick_failed error=\"{}\"", e.what());
      }
      lock.lock();
    }
  });
}

RoomTicker::~RoomTicker() { stop(); }

void RoomTicker::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  std::call_once(joined_, [this] {
    if (thread_.joinable()) thread_.join();
  });
}

}  // namespace fayin::rooms
