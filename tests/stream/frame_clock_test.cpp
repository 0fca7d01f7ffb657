// The shared clocks of a network thread (ws/frame_clock.hpp): one clock per rate, whatever the number of viewers
// at it; a member's ticks fall on the grid that join() anchored it to; a member that leaves or goes is not ticked
// again, and a clock without members goes. No timing is asserted: the io_context runs until enough ticks came.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "ws/frame_clock.hpp"

namespace {
using fayin::ws::FrameClocks;
using fayin::ws::FrameTicked;
using Clock = FrameClocks::Clock;

struct Member : FrameTicked {
  std::vector<Clock::time_point> dues;
  std::size_t stop_after = 0;  // leave the clock after this many ticks (0: never)
  void on_tick(Clock::time_point due, Clock::time_point) override {
    dues.push_back(due);
    if (stop_after && dues.size() >= stop_after) FrameClocks::leave(*this);
  }
};

// Runs the io_context one handler at a time until done() or no work is left.
template <class Done>
void run_until(boost::asio::io_context& ioc, Done done) {
  while (!done() && ioc.run_one() > 0) {}
}

double seconds_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

TEST(FrameClocks, ViewersAtOneRateShareOneClockAndAnotherRateGetsItsOwn) {
  boost::asio::io_context ioc(1);
  auto& clocks = FrameClocks::of(ioc);
  auto a = std::make_shared<Member>(), b = std::make_shared<Member>(), c = std::make_shared<Member>();
  const auto now = Clock::now();
  clocks.join(a, 60.0, now);
  clocks.join(b, 60.0, now);
  EXPECT_EQ(clocks.clock_count(), 1u);
  clocks.join(c, 15.0, now);
  EXPECT_EQ(clocks.clock_count(), 2u);
  clocks.join(c, 60.0, now);  // a speed change moves it: the 15/s clock has no member left and goes at its tick
  run_until(ioc, [&] { return c->dues.size() >= 3 && clocks.clock_count() == 1; });
  EXPECT_EQ(clocks.clock_count(), 1u);
  // Members of one clock are ticked with the same due time.
  ASSERT_GE(a->dues.size(), 3u);
  ASSERT_GE(b->dues.size(), 3u);
  EXPECT_EQ(a->dues[0], b->dues[0]);
  EXPECT_EQ(a->dues[2], b->dues[2]);
}

TEST(FrameClocks, TicksFallHalfAnIntervalAfterTheGridThatJoinAnchoredTo) {
  boost::asio::io_context ioc(1);
  auto& clocks = FrameClocks::of(ioc);
  auto first = std::make_shared<Member>(), late = std::make_shared<Member>();
  constexpr double kRate = 50.0;
  const Clock::time_point start = Clock::now();
  const Clock::time_point anchor0 = clocks.join(first, kRate, start);
  EXPECT_EQ(anchor0, start);  // a new clock starts at the join
  run_until(ioc, [&] { return first->dues.size() >= 2; });
  const Clock::time_point anchor1 = clocks.join(late, kRate, Clock::now());
  // The later member's anchor is a tick of the same grid, at or before its join.
  const double ticks = seconds_between(anchor0, anchor1) * kRate;
  EXPECT_NEAR(ticks, std::round(ticks), 1e-6 * kRate);
  EXPECT_LE(anchor1, Clock::now());
  run_until(ioc, [&] { return late->dues.size() >= 3; });
  for (const auto due : late->dues) {
    const double k = seconds_between(anchor0, due) * kRate - 0.5;  // (k + 1/2) intervals after the grid's start
    EXPECT_NEAR(k, std::round(k), 1e-5) << "a due time off the grid";
    EXPECT_GT(due, anchor1) << "a tick before the member's anchor";
  }
  // Ticks are consecutive grid points unless the thread was late by more than an interval.
  for (std::size_t i = 1; i < late->dues.size(); ++i) EXPECT_GT(late->dues[i], late->dues[i - 1]);
}

TEST(FrameClocks, AMemberThatLeavesOrGoesIsNotTickedAgainAndAnEmptyClockGoes) {
  boost::asio::io_context ioc(1);
  auto& clocks = FrameClocks::of(ioc);
  auto leaver = std::make_shared<Member>(), stayer = std::make_shared<Member>();
  auto goner = std::make_shared<Member>();
  leaver->stop_after = 2;
  const auto now = Clock::now();
  clocks.join(leaver, 100.0, now);
  clocks.join(stayer, 100.0, now);
  clocks.join(goner, 100.0, now);
  run_until(ioc, [&] { return goner->dues.size() >= 1; });
  goner.reset();  // destroyed: its seat is dropped at the next tick
  run_until(ioc, [&] { return stayer->dues.size() >= 6; });
  EXPECT_EQ(leaver->dues.size(), 2u);
  // A member that rejoins the clock it left gets one seat, not two.
  clocks.join(leaver, 100.0, Clock::now());
  clocks.join(leaver, 100.0, Clock::now());
  const std::size_t stayer_before = stayer->dues.size(), leaver_before = leaver->dues.size();
  leaver->stop_after = 0;
  run_until(ioc, [&] { return stayer->dues.size() >= stayer_before + 3; });
  EXPECT_EQ(leaver->dues.size() - leaver_before, stayer->dues.size() - stayer_before);
  FrameClocks::leave(*leaver);
  FrameClocks::leave(*stayer);
  run_until(ioc, [&] { return clocks.clock_count() == 0; });
  EXPECT_EQ(clocks.clock_count(), 0u);
  EXPECT_EQ(ioc.run_one(), 0u) << "an empty clock left its timer armed";
}
