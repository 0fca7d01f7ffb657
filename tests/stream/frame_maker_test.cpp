// A clip shared before its last frame is made (ClipMaker::start, FrameMaker) has the bytes of one made whole: each
// frame equals that frame made alone from its own deformation and the residuals of the one before, whether the
// frames are made in one go or the rest on another thread while a reader takes each as it is published.

#include <gtest/gtest.h>

#include <filesystem>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "clip_inputs.hpp"
#include "deform/head_frame.hpp"
#include "pipeline/utterance.hpp"
#include "stream/basis.hpp"
#include "stream/clip_maker.hpp"
#include "stream/frame_codec.hpp"
#include "stream/frame_maker.hpp"
#include "stream/wire.hpp"
#include "support/paths.hpp"

namespace fayin::stream {
namespace {

ClipRequest table_request(std::string text) {
  ClipRequest request;
  request.text = std::move(text);
  request.timing = pipeline::TimingSource::table;  // no espeak-ng: the same frames on every machine
  return request;
}

std::unique_ptr<ClipMaker> open_maker() {
  auto maker = ClipMaker::open(std::filesystem::path(::fayin::testing::build_scratch_dir()) / "fayin_frame_maker_test.db");
  EXPECT_TRUE(maker) << maker.error();
  return maker ? std::move(*maker) : nullptr;
}

// The residuals of one frame, deformed on a head frame of its own (no buffer reused from another frame).
std::vector<std::uint16_t> residuals_alone(const HeadModel& model, const deform::FrameInput& input, deform::HeadFrame& frame) {
  frame = deform::HeadFrame{};
  deform::deform_head(model.head, model.binding, input, frame);
  std::vector<std::uint16_t> out;
  residuals_of(*model.basis, model.layout, frame, frame_drivers(model.binding, input), static_cast<float>(frame.jaw_angle_rad), out);
  return out;
}

// Frame i of the clip as the wire format defines it, made from nothing but its input and the input before.
std::string frame_alone(const Clip& clip, const std::vector<deform::FrameInput>& inputs, std::size_t i) {
  const HeadModel& model = *clip.head;
  deform::HeadFrame frame;
  std::vector<std::uint16_t> previous;
  if (!clip.is_keyframe(i)) previous = residuals_alone(model, inputs[i - 1], frame);
  const std::vector<std::uint16_t> residual = residuals_alone(model, inputs[i], frame);
  FrameHeader header;
  header.flags = static_cast<std::uint8_t>((clip.is_keyframe(i) ? kFlagKeyframe : 0) | (i + 1 == inputs.size() ? kFlagLastFrame : 0));
  header.clip_key = clip.key_hash;
  header.frame_index = static_cast<std::uint32_t>(i);
  header.time_us = clip.time_us(i);
  header.jaw_angle_rad = static_cast<float>(frame.jaw_angle_rad);
  header.vertex_count = model.layout.vertex_count;
  header.palate_contacts = frame.palate_contacts;
  return frame_message(header, encode_payload(model.layout, frame_drivers(model.binding, inputs[i]), residual, previous));
}

TEST(FrameMaker, AClipMadeWholeHasTheBytesOfEachFrameMadeAlone) {
  auto maker = open_maker();
  ASSERT_TRUE(maker);
  const ClipRequest request = table_request("zhi1 shi4");
  auto made = maker->make(request);
  ASSERT_TRUE(made) << made.error().message;
  const Clip& clip = **made;
  const std::vector<deform::FrameInput> inputs = clip_inputs(request);
  ASSERT_EQ(inputs.size(), clip.frame_count);
  ASSERT_GT(clip.frame_count, 2 * clip.keyframe_interval);  // deltas after a keyframe other than frame 0
  EXPECT_TRUE(clip.complete());
  for (std::size_t i = 0; i < clip.frame_count; ++i) {
    ASSERT_TRUE(clip.frames[i]) << "frame " << i;
    EXPECT_EQ(*clip.frames[i], frame_alone(clip, inputs, i)) << "frame " << i;
    EXPECT_EQ(clip.palate_contacts[i], parse_frame_message(*clip.frames[i])->header.palate_contacts) << "frame " << i;
  }
}

TEST(FrameMaker, TheRestMadeOnAnotherThreadWhileReadGiveTheBytesOfTheClipMadeWhole) {
  auto maker = open_maker();
  ASSERT_TRUE(maker);
  const ClipRequest request = table_request("zhi1 chi1 shi1");
  auto whole = maker->make(request);
  ASSERT_TRUE(whole) << whole.error().message;
  auto started = maker->start(request);
  ASSERT_TRUE(started) << started.error().message;
  const Clip& clip = *started->clip;
  ASSERT_EQ(clip.frame_count, (*whole)->frame_count);
  ASSERT_TRUE(started->finish);
  // Shared before its last frame: its first is made, and what the answer of a POST says of it is all there.
  const std::size_t made_at_start = clip.frames_made();
  EXPECT_GE(made_at_start, 1u);
  EXPECT_LT(made_at_start, clip.frame_count);
  EXPECT_FALSE(clip.frames[clip.frame_count - 1]);
  EXPECT_EQ(clip.timeline.phonemes.size(), (*whole)->timeline.phonemes.size());
  EXPECT_EQ(clip.trajectories_json, (*whole)->trajectories_json);
  EXPECT_EQ(clip.id, (*whole)->id);

  std::thread rest(started->finish);
  // Every frame as it is published, while the rest are made.
  std::size_t compared = 0;
  while (compared < clip.frame_count) {
    const std::size_t made = clip.frames_made();
    for (; compared < made; ++compared) {
      ASSERT_TRUE(clip.frames[compared]) << "frame " << compared;
      EXPECT_EQ(*clip.frames[compared], *(*whole)->frames[compared]) << "frame " << compared;
    }
    std::this_thread::yield();
  }
  rest.join();
  EXPECT_TRUE(clip.wait_complete());
  EXPECT_EQ(clip.palate_contacts, (*whole)->palate_contacts);
}

TEST(FrameMaker, AMakerDroppedBeforeItsLastFrameWakesItsWaitersWithAFailure) {
  auto maker = open_maker();
  ASSERT_TRUE(maker);
  auto started = maker->start(table_request("zhi1 shi4"));
  ASSERT_TRUE(started) << started.error().message;
  std::shared_ptr<const Clip> clip = started->clip;
  const std::size_t made = clip->frames_made();
  std::thread waiter([&] { EXPECT_FALSE(clip->wait_complete()); });
  started->finish = nullptr;  // the making of the rest is dropped (a queue that stops), never run
  waiter.join();
  EXPECT_EQ(clip->frames_made(), made);
  EXPECT_FALSE(clip->complete());
}

}  // namespace
}  // namespace fayin::stream
