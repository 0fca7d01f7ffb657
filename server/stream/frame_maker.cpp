#include "stream/frame_maker.hpp"

#include <algorithm>
#include <span>
#include <string>

#include "stream/basis.hpp"
#include "stream/frame_codec.hpp"
#include "stream/wire.hpp"

namespace fayin::stream {

FrameMaker::FrameMaker(std::shared_ptr<Clip> clip, std::vector<deform::FrameInput> inputs)
    : clip_(std::move(clip)), inputs_(std::move(inputs)) {
  clip_->frame_count = inputs_.size();
  clip_->frames.assign(inputs_.size(), nullptr);
  clip_->palate_contacts.assign(inputs_.size(), 0);
  clip_->progress = std::make_shared<FrameProgress>();
}

FrameMaker::~FrameMaker() {
  if (next_ < inputs_.size()) clip_->progress->fail();
}

void FrameMaker::make_until(std::size_t end) {
  end = std::min(end, inputs_.size());
  while (next_ < end) make_next();
}

void FrameMaker::make_next() {
  const std::size_t i = next_;
  const HeadModel& model = *clip_->head;
  const bool keyframe = clip_->is_keyframe(i);
  deform::deform_head(model.head, model.binding, inputs_[i], frame_);
  const auto jaw_angle_rad = static_cast<float>(frame_.jaw_angle_rad);
  const Drivers drivers = frame_drivers(model.binding, inputs_[i]);
  residuals_of(*model.basis, model.layout, frame_, drivers, jaw_angle_rad, residual_);

  FrameHeader header;
  header.flags = static_cast<std::uint8_t>((keyframe ? kFlagKeyframe : 0) | (i + 1 == inputs_.size() ? kFlagLastFrame : 0));
  header.clip_key = clip_->key_hash;
  header.frame_index = static_cast<std::uint32_t>(i);
  header.time_us = clip_->time_us(i);
  header.jaw_angle_rad = jaw_angle_rad;
  header.vertex_count = model.layout.vertex_count;
  header.palate_contacts = frame_.palate_contacts;
  const std::string payload = encode_payload(model.layout, drivers, residual_, keyframe ? std::span<const std::uint16_t>{} : previous_);
  clip_->frames[i] = std::make_shared<const std::string>(frame_message(header, payload));
  clip_->palate_contacts[i] = frame_.palate_contacts;
  residual_.swap(previous_);
  next_ = i + 1;
  clip_->progress->publish(next_);
}

}  // namespace fayin::stream
