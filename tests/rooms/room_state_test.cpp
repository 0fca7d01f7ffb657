// The room's state and the teacher's control actions (rooms/room_state.hpp): the frame formula of
// docs/rooms.md, every action's change, and bad messages that change nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "rooms/room_state.hpp"

namespace fayin::rooms {
namespace {

using nlohmann::json;

constexpr std::int64_t kT0 = 1'700'000'000'000;

RoomState loaded(std::int64_t frames = 120, double fps = 60) {
  RoomState s;
  EXPECT_TRUE(
      apply_control(s, {{"action", "load"}, {"clips", {{{"id", "abc123"}, {"text", "zhi1"}, {"frames", frames}, {"fps", fps}}}}}, kT0));
  return s;
}

TEST(RoomState, FrameAdvancesAtFpsTimesSpeedFromTheAnchor) {
  RoomState s = loaded();
  ASSERT_TRUE(apply_control(s, {{"action", "play"}, {"speed", 0.25}}, kT0));
  EXPECT_EQ(s.anchor_ms, kT0);
  EXPECT_EQ(frame_at(s, kT0), 0);
  EXPECT_EQ(frame_at(s, kT0 + 1000), 15);  // 60 fps x 0.25
  EXPECT_EQ(frame_at(s, kT0 + 1066), 15);  // floor: frame 16 starts at 1066.7 ms
  EXPECT_EQ(frame_at(s, kT0 + 1067), 16);
  EXPECT_EQ(frame_at(s, kT0 + 100'000), 119);  // held at the last frame without loop
  EXPECT_EQ(frame_at(s, kT0 - 500), 0);        // before the anchor: the anchor's frame
  ASSERT_TRUE(apply_control(s, {{"action", "loop"}, {"on", true}}, kT0));
  EXPECT_EQ(frame_at(s, kT0 + 9000), 135 % 120);  // modulo frames with loop on
}

TEST(RoomState, EveryChangeIncrementsSeqAndKeepsTheCurrentFrame) {
  RoomState s = loaded();
  const std::uint64_t seq = s.seq;
  ASSERT_TRUE(apply_control(s, {{"action", "play"}}, kT0));
  ASSERT_TRUE(apply_control(s, {{"action", "pause"}}, kT0 + 500));  // 30 frames at speed 1
  EXPECT_FALSE(s.playing);
  EXPECT_EQ(s.frame, 30);
  EXPECT_EQ(frame_at(s, kT0 + 5000), 30);
  ASSERT_TRUE(apply_control(s, {{"action", "seek"}, {"frame", 80}}, kT0 + 600));
  EXPECT_EQ(s.frame, 80);
  EXPECT_FALSE(s.playing);  // paused as before
  ASSERT_TRUE(apply_control(s, {{"action", "play"}}, kT0 + 700));
  ASSERT_TRUE(apply_control(s, {{"action", "speed"}, {"speed", 2}}, kT0 + 1200));  // 30 more frames at 1
  EXPECT_EQ(s.frame, 110);
  EXPECT_EQ(s.anchor_ms, kT0 + 1200);
  EXPECT_DOUBLE_EQ(s.speed, 2);
  ASSERT_TRUE(apply_control(s, {{"action", "seek"}, {"frame", 5000}}, kT0 + 1300));
  EXPECT_EQ(s.frame, 119);  // clamped to the last frame
  EXPECT_EQ(s.view, "mid") << "a room opens in the midsagittal cutaway";
  ASSERT_TRUE(apply_control(s, {{"action", "view"}, {"view", "front"}}, kT0));
  EXPECT_EQ(s.view, "front");
  ASSERT_TRUE(apply_control(s, {{"action", "view"}, {"view", "mid"}}, kT0));
  EXPECT_EQ(s.view, "mid");
  ASSERT_TRUE(apply_control(s, {{"action", "view"}, {"view", "side"}}, kT0));
  ASSERT_TRUE(apply_control(s, {{"action", "parts"}, {"parts", {{"tongue", false}}}}, kT0));
  ASSERT_TRUE(apply_control(s, {{"action", "parts"}, {"parts", {{"face", true}}}}, kT0));
  ASSERT_TRUE(apply_control(s, {{"action", "sound"}, {"sound", "left"}}, kT0));
  EXPECT_DOUBLE_EQ(s.exaggeration, 1) << "a room shows the movement as synthesized until the teacher exaggerates";
  ASSERT_TRUE(apply_control(s, {{"action", "exaggerate"}, {"factor", 1.5}}, kT0 + 1400));
  EXPECT_DOUBLE_EQ(s.exaggeration, 1.5);
  EXPECT_EQ(s.frame, 119) << "the exaggeration changes the look, not the timing";
  EXPECT_EQ(s.anchor_ms, kT0 + 1300);
  EXPECT_EQ(s.view, "side");
  EXPECT_EQ(s.parts, (std::map<std::string, bool>{{"face", true}, {"tongue", false}}));  // merged
  EXPECT_EQ(s.sound, "left");
  EXPECT_EQ(s.seq, seq + 13);
}

TEST(RoomState, PlayAfterTheEndStartsAgainAndLoadResets) {
  RoomState s = loaded(10, 10);
  ASSERT_TRUE(apply_control(s, {{"action", "play"}}, kT0));
  ASSERT_TRUE(apply_control(s, {{"action", "pause"}}, kT0 + 5000));
  EXPECT_EQ(s.frame, 9);
  ASSERT_TRUE(apply_control(s, {{"action", "play"}}, kT0 + 6000));
  EXPECT_EQ(s.frame, 0);
  // Still playing but held on the last frame (no loop): play starts again from 0 too, as the page's play does.
  ASSERT_TRUE(apply_control(s, {{"action", "play"}}, kT0 + 20'000));
  EXPECT_TRUE(s.playing);
  EXPECT_EQ(s.frame, 0);
  EXPECT_EQ(s.anchor_ms, kT0 + 20'000);
  EXPECT_EQ(frame_at(s, kT0 + 20'500), 5);
  // Mid-clip, playing: play keeps the current frame.
  ASSERT_TRUE(apply_control(s, {{"action", "play"}}, kT0 + 20'500));
  EXPECT_EQ(s.frame, 5);
  ASSERT_TRUE(apply_control(
      s,
      {{"action", "load"},
       {"model", "paper"},
       {"clips",
        {{{"id", "a"}, {"text", "zi1"}, {"frames", 5}, {"fps", 30}}, {{"id", "b"}, {"text", "zhi1"}, {"frames", 7}, {"fps", 30}}}}},
      kT0 + 7000));
  EXPECT_FALSE(s.playing);
  EXPECT_EQ(s.frame, 0);
  EXPECT_EQ(s.clips.size(), 2u);
  EXPECT_EQ(s.model, "paper");
  const json j = state_json(s);
  for (const char* key : {"seq", "clips", "model", "speaker", "playing", "frame", "anchor_ms", "speed", "loop", "view", "parts", "sound", "exaggeration"})
    EXPECT_TRUE(j.contains(key)) << key;
}

TEST(RoomState, BadControlsNameTheFieldAndChangeNothing) {
  const RoomState before = loaded();
  const std::vector<std::pair<json, std::string>> bad = {
      {{{"action", "fly"}}, "unknown action"},
      {json::object(), "action"},
      {{{"action", "play"}, {"speed", 9}}, "speed"},
      {{{"action", "play"}, {"frame", -1}}, "frame"},
      {{{"action", "play"}, {"frame", 2.5}}, "frame"},
      {{{"action", "play"}, {"loop", "yes"}}, "loop"},
      {{{"action", "seek"}}, "frame"},
      {{{"action", "speed"}, {"speed", 0.01}}, "speed"},
      {{{"action", "view"}, {"view", "top"}}, "view"},
      {{{"action", "parts"}, {"parts", {{"tongue", 1}}}}, "parts.tongue"},
      {{{"action", "sound"}, {"sound", "mono"}}, "sound"},
      {{{"action", "exaggerate"}}, "factor"},
      {{{"action", "exaggerate"}, {"factor", 0.5}}, "factor"},
      {{{"action", "exaggerate"}, {"factor", 3.5}}, "factor"},
      {{{"action", "exaggerate"}, {"factor", "2"}}, "factor"},
      {{{"action", "load"}, {"clips", json::array()}}, "clips"},
      {{{"action", "load"}, {"clips", {{{"id", "a"}, {"text", "x"}, {"frames", 0}, {"fps", 30}}}}}, "clips[0].frames"},
      {{{"action", "load"}, {"clips", {{{"id", "a b"}, {"text", "x"}, {"frames", 3}, {"fps", 30}}}}}, "clips[0].id"},
      {{{"action", "load"}, {"clips", {{{"id", "a"}, {"text", "x"}, {"frames", 3}, {"fps", 0}}}}}, "clips[0].fps"},
  };
  for (const auto& [message, names] : bad) {
    RoomState s = before;
    auto applied = apply_control(s, message, kT0 + 10);
    ASSERT_FALSE(applied) << message.dump();
    EXPECT_NE(applied.error().find(names), std::string::npos) << applied.error();
    EXPECT_EQ(state_json(s), state_json(before)) << message.dump();
  }
  RoomState empty;
  EXPECT_FALSE(apply_control(empty, {{"action", "play"}}, kT0));  // nothing loaded
}

}  // namespace
}  // namespace fayin::rooms
