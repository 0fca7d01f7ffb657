#pragma once
// One clock per frame rate on a network thread (issue 21): every viewer on this io_context that plays at a rate
// (its clip's fps × its speed) is ticked by that rate's one timer, so a frame costs no timer of its own, no
// timerfd re-arming and no hand-off to another thread. A viewer that starts (plays, seeks, resumes, changes speed)
// anchors its frames to the clock's last tick, so its next frame falls on the clock's next tick: at most one
// frame interval earlier than its own clock would have put it, never later.
//
// The clocks of an io_context are an Asio service of it. They assume what http::Server guarantees: the io_context
// runs on one thread, so a tick calls each member on the thread that owns its socket, without a strand hop.
// Members are held weakly; a member leaves by being destroyed or by leave(), and the clock drops its seat at
// the next tick. A clock with no members stops and goes.
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

namespace fayin::ws {

class FrameClocks;

// What a clock ticks: a viewer.
class FrameTicked {
 public:
  using Clock = std::chrono::steady_clock;
  // due: send what is due by then (the tick's time plus half an interval, so a frame on the tick is never
  // missed by rounding); now: the time the tick ran.
  virtual void on_tick(Clock::time_point due, Clock::time_point now) = 0;

 protected:
  ~FrameTicked() = default;

 private:
  friend class FrameClocks;
  const void* clock_ = nullptr;  // the clock it sits on (never dereferenced), nullptr: none
  std::uint64_t seat_ = 0;       // which of its seats there is current
};

class FrameClocks : public boost::asio::execution_context::service {
 public:
  using Clock = std::chrono::steady_clock;
  using key_type = FrameClocks;
  static boost::asio::execution_context::id id;

  explicit FrameClocks(boost::asio::io_context& context);
  ~FrameClocks() override;

  // The io_context's clocks (created on first use).
  static FrameClocks& of(boost::asio::io_context& context) { return boost::asio::use_service<FrameClocks>(context); }

  // Seats member on the clock of rate_hz frames per second (starting that clock at now if it has none), off any
  // other; a member already on it keeps its seat. Returns the clock's last tick at or before now: the time to
  // anchor the member's frames at. Call on the io_context's thread.
  Clock::time_point join(const std::shared_ptr<FrameTicked>& member, double rate_hz, Clock::time_point now);
  // Takes member off its clock (if any).
  static void leave(FrameTicked& member) { member.clock_ = nullptr; }

  std::size_t clock_count() const { return clocks_.size(); }

 private:
  struct Rate;
  void shutdown() override;
  void arm(const std::shared_ptr<Rate>& rate);
  void tick(const std::shared_ptr<Rate>& rate);

  boost::asio::io_context& context_;
  std::map<double, std::shared_ptr<Rate>> clocks_;
  std::uint64_t seats_ = 0;
};

}  // namespace fayin::ws
