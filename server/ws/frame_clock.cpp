#include "ws/frame_clock.hpp"

#include <cmath>

namespace fayin::ws {

boost::asio::execution_context::id FrameClocks::id;

namespace {

FrameClocks::Clock::duration seconds(double s) {
  return std::chrono::duration_cast<FrameClocks::Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

struct FrameClocks::Rate {
  Rate(boost::asio::io_context& context, double rate_hz, Clock::time_point start) : hz(rate_hz), origin(start), timer(context) {}

  // Tick k is at origin + k / hz (computed from k, so rounding does not accumulate).
  Clock::time_point at(std::uint64_t k) const { return origin + seconds(static_cast<double>(k) / hz); }
  // The last tick at or before t.
  std::uint64_t last_before(Clock::time_point t) const {
    if (t <= origin) return 0;
    return static_cast<std::uint64_t>(std::floor(std::chrono::duration<double>(t - origin).count() * hz));
  }

  struct Seat {
    std::weak_ptr<FrameTicked> member;
    std::uint64_t seat = 0;
  };

  const double hz;
  const Clock::time_point origin;
  std::uint64_t next = 1;  // the next tick to run
  boost::asio::steady_timer timer;
  std::vector<Seat> seats;
};

FrameClocks::FrameClocks(boost::asio::io_context& context) : boost::asio::execution_context::service(context), context_(context) {
  // Brings the io_context's timer service up before this one, so that it is shut down after it (Asio shuts its
  // services down newest first) and our timers go while it still stands.
  boost::asio::steady_timer first(context);
}

FrameClocks::~FrameClocks() = default;

void FrameClocks::shutdown() {
  for (auto& [hz, rate] : clocks_) rate->timer.cancel();
  clocks_.clear();
}

FrameClocks::Clock::time_point FrameClocks::join(const std::shared_ptr<FrameTicked>& member, double rate_hz, Clock::time_point now) {
  auto& rate = clocks_[rate_hz];
  if (!rate) {
    rate = std::make_shared<Rate>(context_, rate_hz, now);
    arm(rate);
  }
  if (member->clock_ != rate.get()) {
    member->clock_ = rate.get();
    member->seat_ = ++seats_;
    rate->seats.push_back({member, member->seat_});
  }
  return rate->at(rate->last_before(now));
}

void FrameClocks::arm(const std::shared_ptr<Rate>& rate) {
  rate->timer.expires_at(rate->at(rate->next));
  rate->timer.async_wait([this, weak = std::weak_ptr<Rate>(rate)](const boost::system::error_code& ec) {
    if (ec) return;
    if (auto r = weak.lock()) tick(r);
  });
}

void FrameClocks::tick(const std::shared_ptr<Rate>& rate) {
  const Clock::time_point now = Clock::now();
  // A tick that ran late by more than an interval is the latest one due; the members' playbacks catch up.
  const std::uint64_t k = std::max(rate->next, rate->last_before(now));
  const Clock::time_point due = rate->at(k) + seconds(0.5 / rate->hz);
  auto& seats = rate->seats;
  for (std::size_t i = 0; i < seats.size();) {
    auto member = seats[i].member.lock();
    if (!member || member->clock_ != rate.get() || member->seat_ != seats[i].seat) {
      seats[i] = std::move(seats.back());
      seats.pop_back();
      continue;
    }
    member->on_tick(due, now);  // may leave this clock, or join another (never erases a clock)
    ++i;
  }
  rate->next = k + 1;
  if (seats.empty()) {
    clocks_.erase(rate->hz);
    return;
  }
  arm(rate);
}

}  // namespace fayin::ws
