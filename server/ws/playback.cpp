#include "ws/playback.hpp"

#include <algorithm>
#include <cmath>

namespace fayin::ws {

void Playback::play(std::shared_ptr<const stream::Clip> clip, double speed, bool loop, std::size_t from, Clock::time_point now) {
  clip_ = std::move(clip);
  speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed);
  loop_ = loop;
  paused_ = false;
  ended_ = false;
  last_sent_.reset();
  flush_to_.reset();
  burst_to_.reset();
  seek(from, now);
}

void Playback::seek(std::size_t frame, Clock::time_point now) {
  if (!clip_) return;
  frame = std::min(frame, clip_->frame_count - 1);
  ended_ = false;
  // The viewer needs the keyframe at or before the target and every delta after it: all due now.
  next_ = clip_->keyframe_before(frame);
  last_sent_.reset();
  waiting_ = false;
  anchor(frame, now);
  // The frames up to the target go at once, whatever room the queue has (at most a keyframe interval).
  burst_to_ = frame;
  // A paused viewer that seeks still sees the frame it asked for, and stays paused after it.
  if (paused_) flush_to_ = frame;
}

void Playback::anchor(std::size_t frame, Clock::time_point now) {
  anchor_frame_ = frame;
  anchor_time_ = now;
}

Playback::Clock::time_point Playback::time_of(std::size_t frame) const {
  if (frame <= anchor_frame_) return anchor_time_;
  const double seconds = static_cast<double>(frame - anchor_frame_) / (clip_->request.fps * speed_);
  return anchor_time_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

void Playback::pause(Clock::time_point) {
  if (!clip_) return;
  paused_ = true;
  // A seek's frames not yet sent still go out, so the paused viewer shows the frame it asked for.
  if (burst_to_ && next_ <= *burst_to_) flush_to_ = *burst_to_;
}

void Playback::resume(Clock::time_point now) {
  if (!clip_ || !paused_) return;
  paused_ = false;
  waiting_ = false;
  flush_to_.reset();
  if (next_ >= clip_->frame_count) {  // paused on the last frame (a seek there): the clip has ended
    ended_ = !loop_;
    next_ = 0;
    last_sent_.reset();
  }
  anchor(next_, now);
}

void Playback::set_speed(double speed, Clock::time_point now) {
  speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed);
  if (clip_) anchor(next_, now);
}

void Playback::stop() {
  clip_.reset();
  waiting_ = false;
  flush_to_.reset();
  burst_to_.reset();
  paused_ = false;
  ended_ = false;
  last_sent_.reset();
}

void Playback::offer(std::size_t frame, std::size_t& room, Due& due) {
  const bool key = clip_->is_keyframe(frame);
  const bool chained = last_sent_ && *last_sent_ + 1 == frame;
  const bool burst = burst_to_ && frame <= *burst_to_;
  if (key || (chained && (room > 0 || burst))) {
    due.frames.push_back(clip_->frames[frame]);
    due.times.push_back(time_of(frame));
    if (burst && frame == *burst_to_) burst_to_.reset();
    if (room > 0) --room;
    last_sent_ = frame;
    return;
  }
  ++due.dropped;
}

Playback::Due Playback::advance(Clock::time_point now, std::size_t room, std::optional<Clock::time_point> restart) {
  Due due;
  // A clip may still be being made (stream::ClipMaker::start): a frame not made yet is never sent; it goes on a
  // later call, when it is made.
  const std::size_t made = clip_ ? clip_->frames_made() : 0;
  if (flushing()) {
    for (; next_ <= *flush_to_ && next_ < clip_->frame_count; ++next_) {
      if (next_ >= made) return due;
      offer(next_, room, due);
    }
    flush_to_.reset();
    return due;
  }
  if (!playing()) return due;
  const std::size_t n = clip_->frame_count;
  if (next_ >= n) {  // cannot happen after the checks below; kept so no index ever passes the end
    ended_ = due.ended = true;
    return due;
  }
  // A clip whose making failed (clip.hpp FrameProgress) ends at the last frame made.
  if (next_ >= made && clip_->progress && clip_->progress->failed()) {
    ended_ = due.ended = true;
    return due;
  }
  // Waiting for a frame still being made: nothing is due until it is, and then playback goes on from it at this
  // call's time, as after a pause, rather than sending every frame that fell due meanwhile at once (more than the
  // queue's room: the deltas past it would be dropped).
  if (waiting_) {
    if (next_ >= made) return due;
    anchor(std::max(next_, anchor_frame_), restart.value_or(now));
    waiting_ = false;
  }
  // A viewer whose timer fired far too late (a stalled machine) skips to now rather than bursting.
  const double behind_s = std::chrono::duration<double>(now - time_of(next_)).count();
  if (behind_s > kMaxCatchUp_s) {
    const auto skip = static_cast<std::size_t>(behind_s * clip_->request.fps * speed_);
    due.dropped += skip;
    std::size_t target = next_ + skip;
    if (target >= n && !loop_) {
      ended_ = due.ended = true;
      return due;
    }
    due.looped = target >= n;
    next_ = target % n;
    last_sent_.reset();
    burst_to_.reset();
    anchor(next_, now);
  }
  while (next_ < n && time_of(next_) <= now) {
    if (next_ >= made) {
      waiting_ = true;
      break;
    }
    offer(next_, room, due);
    ++next_;
    if (next_ < n) continue;
    if (!loop_) {
      ended_ = due.ended = true;
      break;
    }
    // Frame 0 follows the last frame one frame interval later.
    const Clock::time_point wrap = time_of(n);
    next_ = 0;
    last_sent_.reset();
    burst_to_.reset();
    anchor(0, wrap);
    due.looped = true;
  }
  return due;
}

std::optional<Playback::Clock::time_point> Playback::next_time() const {
  if (flushing()) return anchor_time_;
  if (!playing()) return std::nullopt;
  return time_of(next_);
}

}  // namespace fayin::ws
