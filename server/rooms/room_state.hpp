#pragma once
// What everyone in a tele-rehab room sees (docs/rooms.md, STATE): the clip or pair, the playback position as a
// frame at a server time, speed, loop, view, parts, sound and exaggeration; and the teacher's control actions that change
// it. Plain values and JSON; no Beast, no clock of its own (times are Unix ms passed in).
#include <cstdint>
#include <expected>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace fayin::rooms {

// Limits of a control message, named where they are checked.
inline constexpr double kMinSpeed = 0.05;
inline constexpr double kMaxSpeed = 4.0;
inline constexpr std::size_t kMaxClips = 2;  // one clip, or a pair
inline constexpr std::int64_t kMaxClipFrames = 1'000'000;
inline constexpr double kMaxClipFps = 240.0;
inline constexpr std::size_t kMaxClipIdLength = 64;
inline constexpr std::size_t kMaxClipTextBytes = 200;  // records::kMaxTextLength
inline constexpr std::size_t kMaxNameBytes = 64;       // model, speaker, a part's name
inline constexpr std::size_t kMaxParts = 32;
// Pair mode's exaggeration factor (web/js/pair.js kExaggerationRange): each head's articulator drawn this many
// times as far from the other's.
inline constexpr double kMinExaggeration = 1.0;
inline constexpr double kMaxExaggeration = 3.0;

struct ClipRef {
  std::string id;    // a clip of the cache (POST /api/v1/clips), "3f2a..."
  std::string text;  // what it says, so a page whose cache lost it can make it again
  std::int64_t frames = 0;
  double fps = 0;
};

struct RoomState {
  std::uint64_t seq = 0;       // increases with every change
  std::vector<ClipRef> clips;  // empty until the first load
  std::string model = "cm";
  std::string speaker = "default";
  bool playing = false;
  std::int64_t frame = 0;      // the first clip's frame shown at anchor_ms
  std::int64_t anchor_ms = 0;  // server time, Unix ms
  double speed = 1.0;
  bool loop = false;
  std::string view = "mid";           // mid (the midsagittal cutaway), front, side, both (front and side)
  std::map<std::string, bool> parts;  // head parts shown (true) or hidden; absent: the page's default
  std::string sound = "both";         // left, right, both (pair mode)
  double exaggeration = 1.0;          // pair mode: 1 (the movement as synthesized) to 3
};

// The first clip's frame shown at server time t_ms: while playing frame + floor((t - anchor) x fps x speed /
// 1000), modulo frames with loop on, held at frames - 1 without; the stored frame otherwise.
std::int64_t frame_at(const RoomState& state, std::int64_t t_ms);

nlohmann::json state_json(const RoomState& state);

// Applies a control message {"type":"control","action":...} at now_ms and increments seq; on a bad message the
// state is unchanged and the error names the field ("play: 'speed' must be a number in [0.05, 4]").
std::expected<void, std::string> apply_control(RoomState& state, const nlohmann::json& message, std::int64_t now_ms);

}  // namespace fayin::rooms
