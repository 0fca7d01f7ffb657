// Quantization, the frame codec, wire messages, the clip cache and a viewer's playback rules.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <thread>

#include "mesh/default_head.hpp"
#include "store/default_speaker.hpp"

#include "stream/clip_cache.hpp"
#include "stream/frame_codec.hpp"
#include "stream/quantize.hpp"
#include "stream/wire.hpp"
#include "ws/playback.hpp"

namespace fayin::stream {
namespace {

TEST(Quantize, RoundTripsWithinHalfAStepAndClampsOutsideTheBox) {
  QuantizationBox box;
  box.min_mm = Eigen::Vector3d(-100, -80, -120);
  box.step_mm = Eigen::Vector3d(200, 160, 240) / 65535.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int i = 0; i < 1000; ++i) {
    const double x = u(rng);
    EXPECT_LE(std::abs(dequantize(quantize(x, box, 0), box, 0) - x), 0.5 * box.step_mm[0] + 1e-12);
  }
  EXPECT_EQ(quantize(-1e9, box, 1), 0);
  EXPECT_EQ(quantize(1e9, box, 1), 65535);
  EXPECT_EQ(quantize(std::nan(""), box, 2), 0);
}

// The step's justification (quantize.hpp, docs/streaming.md): the closest thing any view draws is the mid view's
// cut plane, 187 mm from its eye (web/js/head_view.js kViewSpecs), with a 30° vertical field of view, in an image
// at most 2048 pixels high (render::kMaxImageSide). Rounding to the grid must move a coordinate by at most a
// quarter of a pixel there.
TEST(Quantize, HalfAStepIsUnderAQuarterPixelAtTheClosestViewAtTheLargestImage) {
  constexpr double kMidDistance_mm = 187.0, kFieldOfView_deg = 30.0, kLargestImage_px = 2048.0;
  const double pixel_mm = 2.0 * kMidDistance_mm * std::tan(kFieldOfView_deg / 2.0 * std::numbers::pi / 180.0) / kLargestImage_px;
  EXPECT_NEAR(pixel_mm, 0.0489, 0.0001);
  EXPECT_LE(0.5 * kViewerStep_mm, 0.25 * pixel_mm);
}

TEST(Quantize, TheDefaultHeadsBoxHasTheViewerStepOnEveryAxisAndHoldsTheGrownBox) {
  auto speaker = store::default_speaker();
  ASSERT_TRUE(speaker) << speaker.error().message;
  const mesh::Head head = mesh::default_head(speaker->rest_mm);
  const QuantizationBox box = quantization_box(head);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(box.step_mm[axis], kViewerStep_mm) << "axis " << axis;
    double lo = INFINITY, hi = -INFINITY;
    for (const mesh::PartMesh& p : head.parts) {
      lo = std::min(lo, p.vertices_mm.col(axis).minCoeff());
      hi = std::max(hi, p.vertices_mm.col(axis).maxCoeff());
    }
    // Every position of the rest box grown by kBoxMargin on each side has a code, not clamped.
    EXPECT_LT(quantize(hi + kBoxMargin * (hi - lo), box, axis), 65535) << "axis " << axis;
    EXPECT_NEAR(dequantize(quantize(lo, box, axis), box, axis), lo, 0.5 * kViewerStep_mm + 1e-12);
  }
  // A box too long for 65,535 viewer steps gets the step that spans it.
  mesh::Head huge;
  huge.parts.resize(1);
  huge.parts[0].vertices_mm = mesh::Vertices(2, 3);
  huge.parts[0].vertices_mm << 0, 0, 0, 5000, 1, 1;
  const QuantizationBox big = quantization_box(huge);
  EXPECT_NEAR(big.step_mm[0], 5000 * (1 + 2 * kBoxMargin) / 65535.0, 1e-9);
  EXPECT_EQ(big.step_mm[1], kViewerStep_mm);
}

std::vector<std::uint16_t> random_residuals(std::size_t vertices, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint16_t> c(vertices * kCodesPerVertex);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = i % 4 == 3 ? 0 : static_cast<std::uint16_t>(rng());
  return c;
}

// Three streamed parts of 400, 350 and 250 vertices.
StreamLayout three_parts() {
  StreamLayout layout;
  for (std::uint32_t n : {400u, 350u, 250u}) {
    layout.parts.push_back({mesh::Part::face, layout.parts.size(), layout.vertex_count, n});
    layout.vertex_count += n;
  }
  return layout;
}

Drivers some_drivers(float scale) {
  Drivers d{};
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = scale * static_cast<float>(i) - 3.25f;
  return d;
}

std::uint8_t part_mask(const std::string& payload) { return static_cast<std::uint8_t>(payload.at(0)); }

TEST(FrameCodec, KeyframeAndDeltaChainReproduceEveryFramesResidualsAndDrivers) {
  const StreamLayout layout = three_parts();
  std::vector<std::vector<std::uint16_t>> frames = {random_residuals(layout.vertex_count, 1)};
  for (unsigned f = 1; f < 5; ++f) {  // small moves plus wrap-around at 0 and 65535
    auto next = frames.back();
    for (std::size_t i = 0; i < next.size(); i += 4) next[i] = static_cast<std::uint16_t>(next[i] + (i % 7) - 3);
    frames.push_back(next);
  }
  std::vector<std::uint16_t> decoded(frames[0].size(), 7);
  Drivers drivers{};
  ASSERT_TRUE(decode_payload(encode_payload(layout, some_drivers(1.0f), frames[0], {}), true, layout, decoded, drivers));
  EXPECT_EQ(decoded, frames[0]);
  EXPECT_EQ(drivers, some_drivers(1.0f));
  for (std::size_t f = 1; f < frames.size(); ++f) {
    const Drivers sent = some_drivers(static_cast<float>(f));
    ASSERT_TRUE(decode_payload(encode_payload(layout, sent, frames[f], frames[f - 1]), false, layout, decoded, drivers));
    EXPECT_EQ(decoded, frames[f]) << "frame " << f;
    EXPECT_EQ(drivers, sent) << "frame " << f;
  }
}

// A part whose residuals are zero (a keyframe) or did not change (a delta) sends no block: a frame the drivers
// predict exactly is its 100 bytes of part mask and drivers, and a delta carries only the parts that changed;
// decoded, the parts without a block are zero (keyframe) or keep their residuals (delta).
TEST(FrameCodec, OnlyThePartsWhoseResidualsChangedSendABlock) {
  const StreamLayout layout = three_parts();
  const std::vector<std::uint16_t> zero(std::size_t{layout.vertex_count} * kCodesPerVertex, 0);
  const std::string still_key = encode_payload(layout, some_drivers(2.0f), zero, {});
  EXPECT_EQ(part_mask(still_key), 0);
  EXPECT_EQ(still_key.size(), 4 + 12 * kDriverCount);
  std::vector<std::uint16_t> decoded(zero.size(), 9);
  Drivers drivers{};
  ASSERT_TRUE(decode_payload(still_key, true, layout, decoded, drivers));
  EXPECT_EQ(decoded, zero);

  std::vector<std::uint16_t> moved = zero;
  moved[(std::size_t{layout.parts[1].first_vertex} + 17) * kCodesPerVertex + 2] = static_cast<std::uint16_t>(-3);  // part 1 only
  const std::string key = encode_payload(layout, some_drivers(2.0f), moved, {});
  EXPECT_EQ(part_mask(key), 0b010);
  ASSERT_TRUE(decode_payload(key, true, layout, decoded, drivers));
  EXPECT_EQ(decoded, moved);
  EXPECT_EQ(encode_payload(layout, some_drivers(3.0f), moved, moved).size(), 4 + 12 * kDriverCount) << "a still delta";
  std::vector<std::uint16_t> next = moved;
  next[5 * kCodesPerVertex] = 1;  // part 0
  const std::string delta = encode_payload(layout, some_drivers(3.0f), next, moved);
  EXPECT_EQ(part_mask(delta), 0b001);
  ASSERT_TRUE(decode_payload(delta, false, layout, decoded, drivers));
  EXPECT_EQ(decoded, next) << "part 1 keeps its residuals, part 0 moved";
}

TEST(FrameCodec, DecodeRejectsMalformedPayload) {
  const StreamLayout layout = three_parts();
  std::vector<std::uint16_t> residual(std::size_t{layout.vertex_count} * kCodesPerVertex);
  Drivers drivers{};
  const std::string good = encode_payload(layout, some_drivers(1.0f), random_residuals(layout.vertex_count, 3), {});
  ASSERT_TRUE(decode_payload(good, true, layout, residual, drivers));
  EXPECT_FALSE(decode_payload("", true, layout, residual, drivers));
  EXPECT_FALSE(decode_payload(good.substr(0, 99), true, layout, residual, drivers)) << "cut inside the drivers";
  EXPECT_FALSE(decode_payload(good.substr(0, good.size() - 1), true, layout, residual, drivers)) << "cut inside the last block";
  EXPECT_FALSE(decode_payload(good + "x", true, layout, residual, drivers)) << "a byte after the last block";
  std::string other_drivers = good;
  other_drivers[1] = 9;
  EXPECT_FALSE(decode_payload(other_drivers, true, layout, residual, drivers));
  std::string fourth_part = good;
  fourth_part[0] = static_cast<char>(0b1111);
  EXPECT_FALSE(decode_payload(fourth_part, true, layout, residual, drivers)) << "the layout has three parts";
  std::string long_block = good;
  long_block[100] = '\x7f';
  long_block[103] = '\x7f';
  EXPECT_FALSE(decode_payload(long_block, true, layout, residual, drivers)) << "a block longer than the payload";
}

TEST(Wire, HeaderRoundTripsAndMalformedMessagesAreRejected) {
  FrameHeader h;
  h.flags = kFlagKeyframe | kFlagLastFrame;
  h.clip_key = 0x0123456789abcdefULL;
  h.frame_index = 42;
  h.time_us = 700000;
  h.jaw_angle_rad = -0.125f;
  h.vertex_count = 11353;
  h.palate_contacts = 0x2000000000000021ULL;  // electrodes 0, 5 and 61
  const std::string m = frame_message(h, "payload");
  ASSERT_EQ(m.size(), kFrameHeaderBytes + 7);
  ASSERT_EQ(kFrameHeaderBytes, 40u);
  EXPECT_EQ(m.substr(0, 4), "FYFR");
  auto p = parse_frame_message(m);
  ASSERT_TRUE(p) << p.error();
  EXPECT_EQ(p->header.clip_key, h.clip_key);
  EXPECT_EQ(p->header.frame_index, 42u);
  EXPECT_EQ(p->header.time_us, 700000u);
  EXPECT_EQ(p->header.jaw_angle_rad, -0.125f);
  EXPECT_EQ(p->header.vertex_count, 11353u);
  EXPECT_EQ(p->header.palate_contacts, h.palate_contacts);
  EXPECT_TRUE(p->header.keyframe());
  EXPECT_EQ(p->payload, "payload");
  // A 32-byte header (before the contacts) still reads, with no contacts.
  std::string old = m.substr(0, 32) + "payload";
  old[6] = 32;
  auto q = parse_frame_message(old);
  ASSERT_TRUE(q) << q.error();
  EXPECT_EQ(q->header.palate_contacts, 0u);
  EXPECT_EQ(q->payload, "payload");
  EXPECT_FALSE(parse_frame_message(m.substr(0, 31)));
  std::string bad = m;
  bad[0] = 'X';
  EXPECT_FALSE(parse_frame_message(bad));
  EXPECT_EQ(static_cast<std::uint8_t>(m[4]), kWireVersion);
  bad = m;
  bad[4] = 9;
  EXPECT_FALSE(parse_frame_message(bad));
  // Version 2 (every vertex's grid codes) is refused, not decoded as this version: its payload is not residuals.
  bad[4] = 2;
  auto v2 = parse_frame_message(bad);
  ASSERT_FALSE(v2);
  EXPECT_EQ(v2.error(), "frame: version 2, this reader knows 3");
  bad = m;
  bad[6] = 100;  // header size beyond the message
  EXPECT_FALSE(parse_frame_message(bad));
}

// A clip of n frames with recognizable messages "f<i>", as a Playback sees it.
std::shared_ptr<const Clip> fake_clip(std::size_t n, std::size_t keyframe_interval, double fps, std::string id = "c") {
  auto c = std::make_shared<Clip>();
  c->id = id;
  c->key = id;
  c->request.fps = fps;
  c->frame_count = n;
  c->keyframe_interval = keyframe_interval;
  for (std::size_t i = 0; i < n; ++i) c->frames.push_back(std::make_shared<const std::string>("f" + std::to_string(i)));
  return c;
}

// The same clip as if it were still being made (stream::ClipMaker::start): only its first `made` frames are.
std::shared_ptr<const Clip> clip_being_made(std::size_t n, std::size_t keyframe_interval, double fps, std::size_t made,
                                            std::shared_ptr<FrameProgress>& progress) {
  auto c = std::const_pointer_cast<Clip>(fake_clip(n, keyframe_interval, fps));
  progress = std::make_shared<FrameProgress>();
  progress->publish(made);
  c->progress = progress;
  return c;
}

std::vector<std::string> names(const ws::Playback::Due& d) {
  std::vector<std::string> out;
  for (const auto& f : d.frames) out.push_back(*f);
  return out;
}

using Clock = ws::Playback::Clock;
using std::chrono::milliseconds;

TEST(Wire, ABundleRoundTripsItsFramesAndWaitsAndMalformedBundlesAreRejected) {
  const std::vector<std::string> frames = {std::string(40, 'a'), std::string(7, 'b'), std::string(0, 'c')};
  const std::vector<stream::BundleEntry> entries = {{40, 0}, {7, 16'667}, {0, 33'333}};
  const std::string m = stream::bundle_header(entries) + frames[0] + frames[1] + frames[2];
  ASSERT_EQ(m.size(), 8u + 3 * 8 + 47);
  EXPECT_EQ(m.substr(0, 5), std::string("FYFB\x01"));
  EXPECT_TRUE(stream::is_bundle(m));
  EXPECT_FALSE(stream::is_bundle(std::string("FYFR") + std::string(36, '\0')));
  const auto parsed = stream::parse_bundle(m);
  ASSERT_TRUE(parsed) << parsed.error();
  ASSERT_EQ(parsed->size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ((*parsed)[i].message, frames[i]);
    EXPECT_EQ((*parsed)[i].wait_us, entries[i].wait_us);
  }
  EXPECT_THROW(stream::bundle_header(std::vector<stream::BundleEntry>{{1, 0}}), std::invalid_argument);
  auto error_of = [](const std::string& bad) {
    const auto r = stream::parse_bundle(bad);
    return r ? std::string("accepted") : r.error();
  };
  EXPECT_NE(error_of(m.substr(0, 6)).find("shorter than its 8-byte header"), std::string::npos);
  EXPECT_NE(error_of(m.substr(0, m.size() - 1)).find("frame 1 of 3 runs past the message"), std::string::npos);
  EXPECT_NE(error_of(m + "x").find("1 bytes after the last frame"), std::string::npos);
  EXPECT_NE(error_of(m.substr(0, 20)).find("end inside their lengths"), std::string::npos);
  std::string v2 = m;
  v2[4] = 2;
  EXPECT_NE(error_of(v2).find("version 2"), std::string::npos);
  std::string one = m;
  one[6] = 1;
  EXPECT_NE(error_of(one).find("1 frames (at least 2)"), std::string::npos);
}

TEST(Playback, PacesFramesAtTheClipRateTimesTheSpeed) {
  ws::Playback p;
  const Clock::time_point t0{};
  p.play(fake_clip(10, 5, 10.0), 0.5, false, 0, t0);  // 10 fps at half speed: a frame every 200 ms
  EXPECT_EQ(names(p.advance(t0, 8)), std::vector<std::string>{"f0"});
  EXPECT_TRUE(names(p.advance(t0 + milliseconds(199), 8)).empty());
  EXPECT_FALSE(p.advance(t0 + milliseconds(199), 8).ended);
  EXPECT_EQ(*p.next_time(), t0 + milliseconds(200));
  EXPECT_EQ(names(p.advance(t0 + milliseconds(200), 8)), std::vector<std::string>{"f1"});
  EXPECT_EQ(p.advance(t0 + milliseconds(1000), 8).frames.size(), 4u);  // f2 ... f5, late but within the catch-up bound
  const auto last = p.advance(t0 + milliseconds(1800), 8);
  EXPECT_EQ(names(last), (std::vector<std::string>{"f6", "f7", "f8", "f9"}));
  EXPECT_TRUE(last.ended);
  EXPECT_FALSE(p.next_time());
}

TEST(Playback, ASlowViewerLosesDeltasUntilTheNextKeyframeButNeverAKeyframe) {
  ws::Playback p;
  const Clock::time_point t0{};
  p.play(fake_clip(12, 4, 100.0), 1.0, false, 0, t0);
  EXPECT_EQ(names(p.advance(t0, 0)), std::vector<std::string>{"f0"});  // a keyframe goes even with no room
  auto d = p.advance(t0 + milliseconds(10), 0);                        // f1 dropped: no room
  EXPECT_TRUE(d.frames.empty());
  EXPECT_EQ(d.dropped, 1u);
  d = p.advance(t0 + milliseconds(30), 8);  // f2, f3 follow a lost delta: useless; dropped
  EXPECT_TRUE(d.frames.empty());
  EXPECT_EQ(d.dropped, 2u);
  d = p.advance(t0 + milliseconds(50), 8);  // f4 is a keyframe, f5 chains on it
  EXPECT_EQ(names(d), (std::vector<std::string>{"f4", "f5"}));
}

TEST(Playback, SeekSendsTheKeyframeBeforeAndTheDeltasUpToTheTarget) {
  ws::Playback p;
  const Clock::time_point t0{};
  p.play(fake_clip(20, 5, 10.0), 1.0, false, 0, t0);
  (void)p.advance(t0, 8);
  p.seek(13, t0 + milliseconds(50));
  EXPECT_EQ(names(p.advance(t0 + milliseconds(50), 8)), (std::vector<std::string>{"f10", "f11", "f12", "f13"}));
  EXPECT_EQ(*p.next_time(), t0 + milliseconds(150));
}

TEST(Playback, LoopWrapsToFrameZeroAndPauseHoldsTheFrame) {
  ws::Playback p;
  const Clock::time_point t0{};
  p.play(fake_clip(3, 2, 10.0), 1.0, true, 0, t0);
  auto d = p.advance(t0 + milliseconds(350), 8);
  EXPECT_EQ(names(d), (std::vector<std::string>{"f0", "f1", "f2", "f0"}));
  EXPECT_TRUE(d.looped);
  p.pause(t0 + milliseconds(350));
  EXPECT_TRUE(p.advance(t0 + milliseconds(5000), 8).frames.empty());
  p.resume(t0 + milliseconds(5000));
  EXPECT_EQ(names(p.advance(t0 + milliseconds(5000), 8)), std::vector<std::string>{"f1"});
}

TEST(Playback, SeekingWhilePausedShowsTheTargetAndStaysPaused) {
  ws::Playback p;
  const Clock::time_point t0{};
  p.play(fake_clip(20, 5, 10.0), 1.0, false, 0, t0);
  (void)p.advance(t0, 8);
  p.pause(t0);
  p.seek(7, t0 + milliseconds(10));
  EXPECT_EQ(p.next_time(), t0 + milliseconds(10));
  EXPECT_EQ(names(p.advance(t0 + milliseconds(10), 8)), (std::vector<std::string>{"f5", "f6", "f7"}));
  EXPECT_FALSE(p.next_time());
  EXPECT_TRUE(p.advance(t0 + milliseconds(3000), 8).frames.empty());
  p.resume(t0 + milliseconds(3000));
  EXPECT_EQ(names(p.advance(t0 + milliseconds(3000), 8)), std::vector<std::string>{"f8"});
}

TEST(Playback, ResumingAfterAPausedSeekToTheLastFrameEndsWithoutPassingTheEnd) {
  ws::Playback p;
  const Clock::time_point t0{};
  p.play(fake_clip(6, 3, 10.0), 1.0, false, 0, t0);
  (void)p.advance(t0, 8);
  p.pause(t0);
  p.seek(1000, t0);  // clamped to the last frame, 5
  EXPECT_EQ(names(p.advance(t0, 8)), (std::vector<std::string>{"f3", "f4", "f5"}));
  p.resume(t0 + milliseconds(10));
  const auto d = p.advance(t0 + milliseconds(5000), 8);
  EXPECT_TRUE(d.frames.empty());
  EXPECT_FALSE(p.next_time());
}

TEST(Playback, ASeekBurstReachesItsTargetWhateverTheQueueRoom) {
  ws::Playback p;
  const Clock::time_point t0{};
  p.play(fake_clip(40, 30, 60.0), 1.0, false, 28, t0);  // keyframe 0, then 28 deltas at once
  const auto d = p.advance(t0, 2);
  ASSERT_EQ(d.frames.size(), 29u);
  EXPECT_EQ(*d.frames.back(), "f28");
  EXPECT_EQ(d.dropped, 0u);
  // After the burst the room counts again.
  EXPECT_TRUE(p.advance(t0 + milliseconds(17), 0).frames.empty());
}

TEST(Playback, ATimerFarTooLateSkipsAheadInsteadOfBursting) {
  ws::Playback p;
  const Clock::time_point t0{};
  p.play(fake_clip(1000, 10, 100.0), 1.0, false, 0, t0);
  (void)p.advance(t0, 8);
  const auto d = p.advance(t0 + milliseconds(5000), 8);
  EXPECT_GE(d.dropped, 400u);
  EXPECT_LE(d.frames.size(), 2u);
}

TEST(Playback, AFrameNotMadeYetIsNeitherSentNorDroppedAndGoesOnceItIsMade) {
  ws::Playback p;
  const Clock::time_point t0{};
  std::shared_ptr<FrameProgress> progress;
  p.play(clip_being_made(20, 5, 10.0, 1, progress), 1.0, false, 0, t0);
  EXPECT_EQ(names(p.advance(t0, 8)), std::vector<std::string>{"f0"});
  // f1 to f3 are due at 350 ms, but not made: nothing goes, nothing is lost, and they stay due.
  auto d = p.advance(t0 + milliseconds(350), 8);
  EXPECT_TRUE(d.frames.empty());
  EXPECT_EQ(d.dropped, 0u);
  EXPECT_FALSE(d.ended);
  EXPECT_EQ(p.next_frame(), 1u);
  EXPECT_EQ(*p.next_time(), t0 + milliseconds(100));
  // Made, f1 goes on from then, paced as after a pause: not with the frames that fell due meanwhile in a burst
  // (with room for one frame in the queue, every delta of that burst but the first would have been dropped).
  progress->publish(3);
  d = p.advance(t0 + milliseconds(360), 1);
  EXPECT_EQ(names(d), std::vector<std::string>{"f1"});
  EXPECT_EQ(d.dropped, 0u);
  EXPECT_EQ(*p.next_time(), t0 + milliseconds(460));
  EXPECT_EQ(names(p.advance(t0 + milliseconds(460), 8)), std::vector<std::string>{"f2"});
  EXPECT_TRUE(p.advance(t0 + milliseconds(900), 8).frames.empty());  // f3 not made
  progress->publish(20);
  EXPECT_EQ(names(p.advance(t0 + milliseconds(910), 8)), std::vector<std::string>{"f3"});
  d = p.advance(t0 + milliseconds(1900), 100);  // f4 to f12, due from 1,010 ms on
  EXPECT_EQ(d.frames.size(), 9u);
  EXPECT_EQ(d.dropped, 0u);
  d = p.advance(t0 + milliseconds(2600), 100);
  EXPECT_EQ(names(d).back(), "f19");
  EXPECT_EQ(d.frames.size(), 7u);
  EXPECT_EQ(d.dropped, 0u);
  EXPECT_TRUE(d.ended);
}

TEST(Playback, AFrameMadeLateGoesOnFromTheRestartGivenSoBundledFramesStayOnTheirSlots) {
  // A viewer sent 4 frames a write (docs/streaming.md, "Frames ahead") asks at a tick T for what is due by
  // T + 3.5 intervals; a playback that waited goes on from T, not from the window's end, so its frames fall on
  // T, T + 1, T + 2, T + 3 intervals and none comes more than 3 intervals early.
  ws::Playback p;
  const Clock::time_point t0{};
  std::shared_ptr<FrameProgress> progress;
  p.play(clip_being_made(20, 10, 10.0, 1, progress), 1.0, false, 0, t0);
  EXPECT_EQ(names(p.advance(t0 + milliseconds(350), 8)), std::vector<std::string>{"f0"});
  EXPECT_TRUE(p.advance(t0 + milliseconds(750), 8).frames.empty());  // f1 not made
  progress->publish(20);
  const Clock::time_point tick = t0 + milliseconds(800);
  const auto d = p.advance(tick + milliseconds(350), 8, tick);
  EXPECT_EQ(names(d), (std::vector<std::string>{"f1", "f2", "f3", "f4"}));
  ASSERT_EQ(d.times.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d.times[i], tick + milliseconds(100 * i)) << "f" << i + 1;
  EXPECT_EQ(*p.next_time(), tick + milliseconds(400));
}

TEST(Playback, AClipWhoseMakingFailedEndsAtTheLastFrameMade) {
  ws::Playback p;
  const Clock::time_point t0{};
  std::shared_ptr<FrameProgress> progress;
  p.play(clip_being_made(20, 5, 10.0, 3, progress), 1.0, false, 0, t0);
  EXPECT_EQ(names(p.advance(t0 + milliseconds(500), 8)), (std::vector<std::string>{"f0", "f1", "f2"}));
  EXPECT_FALSE(p.advance(t0 + milliseconds(600), 8).ended);
  progress->fail();
  const auto d = p.advance(t0 + milliseconds(700), 8);
  EXPECT_TRUE(d.frames.empty());
  EXPECT_TRUE(d.ended);
  EXPECT_FALSE(p.next_time());
}

TEST(Playback, APausedSeekPastTheFramesMadeWaitsForThemAndThenShowsItsTarget) {
  ws::Playback p;
  const Clock::time_point t0{};
  std::shared_ptr<FrameProgress> progress;
  p.play(clip_being_made(20, 5, 10.0, 6, progress), 1.0, false, 0, t0);
  (void)p.advance(t0, 8);
  p.pause(t0);
  p.seek(8, t0 + milliseconds(10));
  EXPECT_EQ(names(p.advance(t0 + milliseconds(10), 8)), std::vector<std::string>{"f5"});
  EXPECT_TRUE(p.flushing());
  EXPECT_EQ(p.next_time(), t0 + milliseconds(10));  // still due: the session keeps its seat on the clock
  progress->publish(20);
  EXPECT_EQ(names(p.advance(t0 + milliseconds(20), 8)), (std::vector<std::string>{"f6", "f7", "f8"}));
  EXPECT_FALSE(p.flushing());
  EXPECT_FALSE(p.next_time());
}

TEST(Clip, AClipBeingMadeCountsOnlyItsMadeFramesAndWaitsForTheRest) {
  std::shared_ptr<FrameProgress> progress;
  auto c = clip_being_made(10, 5, 60.0, 4, progress);
  EXPECT_EQ(c->frames_made(), 4u);
  EXPECT_FALSE(c->complete());
  // Its frames not made are counted at the mean size of those made: here all frames are the same size.
  EXPECT_EQ(c->bytes(), fake_clip(10, 5, 60.0)->bytes());
  std::thread maker([&] {
    std::this_thread::sleep_for(milliseconds(20));
    progress->publish(10);
  });
  EXPECT_TRUE(c->wait_complete());
  maker.join();
  EXPECT_TRUE(c->complete());
  std::shared_ptr<FrameProgress> failing;
  auto f = clip_being_made(10, 5, 60.0, 2, failing);
  std::thread fails([&] {
    std::this_thread::sleep_for(milliseconds(20));
    failing->fail();
  });
  EXPECT_FALSE(f->wait_complete());
  fails.join();
  EXPECT_EQ(f->frames_made(), 2u);
}

TEST(ClipCache, EvictsLeastRecentlyUsedWithinItsByteBound) {
  const std::size_t one = fake_clip(100, 10, 60, "a")->bytes();
  ClipCache cache(2 * one + one / 2);
  auto id = [](std::string s) { return ClipMaker::Identity{s, s, 0}; };
  for (std::string name : {"a", "b"}) cache.get_or_make(id(name), [&] { return ClipCache::Made(fake_clip(100, 10, 60, name)); });
  ASSERT_TRUE(cache.find("a"));  // a is now the most recent
  cache.get_or_make(id("c"), [&] { return ClipCache::Made(fake_clip(100, 10, 60, "c")); });
  EXPECT_TRUE(cache.find("a"));
  EXPECT_FALSE(cache.find("b"));
  EXPECT_TRUE(cache.find("c"));
  EXPECT_LE(cache.stats().bytes, cache.max_bytes());
  EXPECT_EQ(cache.stats().evictions, 1u);
}

TEST(ClipCache, RemeasuringAClipThatGrewEvictsTheLeastRecentlyUsedOthers) {
  const std::size_t one = fake_clip(100, 10, 60, "a")->bytes();
  ClipCache cache(3 * one + one / 2);
  auto id = [](std::string s) { return ClipMaker::Identity{s, s, 0}; };
  for (std::string name : {"a", "b"}) cache.get_or_make(id(name), [&] { return ClipCache::Made(fake_clip(100, 10, 60, name)); });
  // c is kept while its first frame alone is made, at an estimate of about one clip; its other frames are longer,
  // and made it is about two: three clips' worth with a and b's two would pass the bound, so a, the least recently
  // used, goes.
  std::shared_ptr<FrameProgress> progress;
  auto c = std::const_pointer_cast<Clip>(clip_being_made(100, 10, 60, 1, progress));
  for (std::size_t i = 1; i < c->frames.size(); ++i) c->frames[i] = std::make_shared<const std::string>(std::string(one / 100, 'x'));
  cache.get_or_make(id("c"), [&] { return ClipCache::Made(c); });
  EXPECT_EQ(cache.stats().clips, 3u);
  EXPECT_EQ(cache.stats().evictions, 0u);
  progress->publish(100);
  cache.remeasure(c);
  EXPECT_FALSE(cache.find("a"));
  ASSERT_TRUE(cache.find("b"));
  EXPECT_TRUE(cache.find("c"));
  EXPECT_EQ(cache.stats().evictions, 1u);
  EXPECT_EQ(cache.stats().bytes, cache.find("b")->bytes() + c->bytes());
  EXPECT_LE(cache.stats().bytes, cache.max_bytes());
}

TEST(ClipCache, ConcurrentRequestsForOneClipMakeItOnce) {
  ClipCache cache;
  std::atomic<int> made{0};
  auto make = [&] {
    ++made;
    std::this_thread::sleep_for(milliseconds(100));
    return ClipCache::Made(fake_clip(10, 5, 60, "x"));
  };
  std::vector<std::thread> threads;
  std::atomic<int> hits{0};
  for (int i = 0; i < 4; ++i) threads.emplace_back([&] { hits += cache.get_or_make(ClipMaker::Identity{"x", "x", 0}, make).hit ? 1 : 0; });
  for (auto& t : threads) t.join();
  EXPECT_EQ(made.load(), 1);
  EXPECT_EQ(hits.load(), 3);
}

}  // namespace
}  // namespace fayin::stream
