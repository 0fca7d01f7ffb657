#pragma once
// One viewer's playback of a clip, as plain logic (no sockets): which frame messages are due at a time, at the
// clip's rate times the playback speed, and which a slow viewer must lose. The session (viewer_session.cpp)
// asks it what to send whenever its timer fires and tells it how much room its send queue has.
//
// Frames are keyframes or deltas from the previous frame (stream/clip.hpp). A delta is only useful to a viewer
// that got the frame before it, so the chain rule: after a frame is dropped, deltas are dropped too until the
// next keyframe, and keyframes are never dropped. Seeking sends the keyframe at or before the target and the
// deltas up to it at once, so the viewer lands exactly on the frame asked for.
//
// A clip is shared once its first frames are made (stream::ClipMaker::start) and the rest follow in order: a frame
// not made yet is never sent, not even dropped; playback waits for it, and goes on from it once it is made, paced
// from then, as after a pause (a burst of the frames that fell due meanwhile would pass the queue's room).
#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stream/clip.hpp"

namespace fayin::ws {

inline constexpr double kMinSpeed = 0.05;  // 20x slower than spoken: a child can follow the tongue
inline constexpr double kMaxSpeed = 4.0;
// Frames due longer ago than this are skipped, not sent in a burst.
inline constexpr double kMaxCatchUp_s = 1.0;

class Playback {
 public:
  using Clock = std::chrono::steady_clock;

  struct Due {
    std::vector<std::shared_ptr<const std::string>> frames;  // to send, in order
    std::vector<Clock::time_point> times;                    // when each of them is due (a seek's: at once)
    std::size_t dropped = 0;                                 // frames skipped for lack of room (or a broken chain)
    bool ended = false;                                      // the last frame was reached and loop is off
    bool looped = false;                                     // playback wrapped to frame 0
  };

  // Starts (or restarts) a clip at a frame; the frames from its keyframe up to it are due at once.
  void play(std::shared_ptr<const stream::Clip> clip, double speed, bool loop, std::size_t from, Clock::time_point now);
  void pause(Clock::time_point now);
  void resume(Clock::time_point now);
  void seek(std::size_t frame, Clock::time_point now);
  void set_speed(double speed, Clock::time_point now);
  void set_loop(bool loop) { loop_ = loop; }
  void stop();

  // The frames due by now. room: how many more deltas the viewer's queue takes now; keyframes are always taken.
  // restart: where a playback that waited for a frame still being made goes on from (the frame is due then and
  // the next ones paced from it); by default now. A viewer sent frames ahead passes the tick its window starts
  // at, so that its frames stay on the clock's slots.
  Due advance(Clock::time_point now, std::size_t room, std::optional<Clock::time_point> restart = std::nullopt);
  // When the next frame is due; nullopt when nothing plays (stopped, paused, ended).
  std::optional<Clock::time_point> next_time() const;

  bool playing() const { return clip_ && !paused_ && !ended_; }
  // Paused, with a seek's frames still to send (they may wait for the clip's frames to be made).
  bool flushing() const { return clip_ && paused_ && flush_to_; }
  bool paused() const { return paused_; }
  bool loop() const { return loop_; }
  double speed() const { return speed_; }
  const std::shared_ptr<const stream::Clip>& clip() const { return clip_; }
  std::size_t next_frame() const { return next_; }  // the next frame to become due

 private:
  Clock::time_point time_of(std::size_t frame) const;
  void anchor(std::size_t frame, Clock::time_point now);
  void offer(std::size_t frame, std::size_t& room, Due& due);

  std::shared_ptr<const stream::Clip> clip_;
  double speed_ = 1.0;
  bool loop_ = false;
  bool paused_ = false;
  bool ended_ = false;
  std::size_t anchor_frame_ = 0;  // frame shown at anchor_time_
  Clock::time_point anchor_time_;
  std::size_t next_ = 0;                  // next frame to consider
  std::optional<std::size_t> last_sent_;  // the frame the viewer's decoder holds (for the chain rule)
  std::optional<std::size_t> flush_to_;   // paused and seeking: frames up to this one are due at once
  std::optional<std::size_t> burst_to_;   // the last seek's target: frames up to it ignore the queue's room
  bool waiting_ = false;                  // frame next_ fell due before it was made (a clip still being made)
};

}  // namespace fayin::ws
