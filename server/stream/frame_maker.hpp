#pragma once
// Makes a clip's frames in order, one at a time: deforms the head for the frame's input (deform/head_frame.hpp),
// takes its residuals from what its drivers predict (basis.hpp), encodes it as a keyframe or as a delta from the
// residuals of the frame before (frame_codec.hpp) and publishes it (clip.hpp, FrameProgress), so that a viewer can
// be sent the first frames while the rest are made (ClipMaker::start). A frame's bytes depend only on its input
// and the frame before's residuals, so making the frames in one go, in pieces or on another thread gives the same
// bytes (tests/stream/frame_maker_test.cpp).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "deform/head_frame.hpp"
#include "stream/clip.hpp"

namespace fayin::stream {

class FrameMaker {
 public:
  // Sizes clip->frames and clip->palate_contacts to the inputs (frames null, contacts 0 until made), sets
  // clip->frame_count and gives the clip a FrameProgress at 0. clip->head, key_hash and keyframe_interval must be
  // set. Nothing else may write to the clip's frames while this maker lives.
  FrameMaker(std::shared_ptr<Clip> clip, std::vector<deform::FrameInput> inputs);
  // A maker destroyed before its last frame (its job dropped, or a throw) marks the clip's progress failed, so that
  // whoever waits for the frames (Clip::wait_complete) is woken instead of waiting for ever.
  ~FrameMaker();
  FrameMaker(const FrameMaker&) = delete;
  FrameMaker& operator=(const FrameMaker&) = delete;

  // Makes the frames from the next one not made up to end (exclusive; at most the frame count), publishing each.
  void make_until(std::size_t end);
  void make_all() { make_until(inputs_.size()); }
  std::size_t made() const { return next_; }
  std::size_t frame_count() const { return inputs_.size(); }

 private:
  void make_next();

  std::shared_ptr<Clip> clip_;
  std::vector<deform::FrameInput> inputs_;
  deform::HeadFrame frame_;              // scratch, reused frame to frame
  std::vector<std::uint16_t> residual_;  // of the frame being made
  std::vector<std::uint16_t> previous_;  // of the frame before it
  std::size_t next_ = 0;
};

}  // namespace fayin::stream
