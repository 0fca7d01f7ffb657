#pragma once
// The binary WebSocket message of one frame (docs/streaming.md specifies it byte by byte). Everything in it
// belongs to the clip, nothing to a viewer, so one encoded message is shared by every viewer of the clip.
//
//   offset size  field
//   0      4     magic "FYFR"
//   4      1     version (kWireVersion): 3 since the payload carries drivers and residuals (basis.hpp, frame_codec.hpp)
//   5      1     flags: bit 0 keyframe, bit 1 last frame of the clip
//   6      2     header size in bytes (kFrameHeaderBytes); a reader skips to it
//   8      8     clip key: the clip id's 16 hex digits as a number
//   16     4     frame index
//   20     4     clip time of the frame in µs (index / fps); the audio position it belongs to
//   24     4     jaw angle, radians (float32): the jaw and lower teeth turn about the hinge by it
//   28     4     vertex count of the payload
//   32     8     palate contacts: bit i set when the tongue touches EPG electrode i (deform/palate_contact.hpp)
//   40     ...   payload: part mask, drivers, residual blocks (frame_codec.hpp)
// All integers little-endian.
#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fayin::stream {

inline constexpr char kFrameMagic[4] = {'F', 'Y', 'F', 'R'};
// A reader refuses any other: version 2's payload was every streamed vertex's codes on the grid, not residuals.
inline constexpr std::uint8_t kWireVersion = 3;
inline constexpr std::size_t kFrameHeaderBytes = 40;
// The header before the palate contacts were added: a reader takes a header this long (contacts 0).
inline constexpr std::size_t kMinFrameHeaderBytes = 32;
inline constexpr std::uint8_t kFlagKeyframe = 1;
inline constexpr std::uint8_t kFlagLastFrame = 2;

struct FrameHeader {
  std::uint8_t flags = 0;
  std::uint64_t clip_key = 0;
  std::uint32_t frame_index = 0;
  std::uint32_t time_us = 0;
  float jaw_angle_rad = 0.0f;
  std::uint32_t vertex_count = 0;
  std::uint64_t palate_contacts = 0;

  bool keyframe() const { return (flags & kFlagKeyframe) != 0; }
};

// Header and payload as one message.
std::string frame_message(const FrameHeader& header, std::string_view payload);

struct ParsedFrame {
  FrameHeader header;
  std::string_view payload;  // into the message
};

// Errors name what is wrong: "frame: 12 bytes, shorter than its 32-byte header", "frame: bad magic", ...
std::expected<ParsedFrame, std::string> parse_frame_message(std::string_view message);

// Several frame messages in one binary WebSocket message, for a viewer that takes frames ahead of their time
// (play's `ahead_ms`, docs/streaming.md "Frames ahead"): one write, one system call, for several frames.
//   offset size  field
//   0      4     magic "FYFB"
//   4      1     bundle version (kBundleVersion), 1
//   5      1     0
//   6      2     frame count n, at least 2
//   8      8 n   for each frame, in order: uint32 its byte length, uint32 how many µs after the message arrives
//                it is due (0: at once)
//   8 + 8 n ...  the n frame messages, back to back
// A frame message alone is sent as it is, never as a bundle of one.
inline constexpr char kBundleMagic[4] = {'F', 'Y', 'F', 'B'};
inline constexpr std::uint8_t kBundleVersion = 1;
inline constexpr std::size_t kBundleHeaderBytes = 8;
inline constexpr std::size_t kBundleEntryBytes = 8;
inline constexpr std::size_t kMaxBundleFrames = 0xFFFF;

struct BundleEntry {
  std::uint32_t bytes = 0;    // the frame message's length
  std::uint32_t wait_us = 0;  // due this long after the bundle arrives
};

// The bundle's header and entries (the frames follow it in the message). entries: 2 … kMaxBundleFrames.
std::string bundle_header(std::span<const BundleEntry> entries);

struct BundledFrame {
  std::string_view message;  // a frame message, into the bundle
  std::uint32_t wait_us = 0;
};

// True when the binary message is a bundle (its magic), whatever its version.
bool is_bundle(std::string_view message);
// Errors name what is wrong: "bundle: 3 frames, but 10 bytes end inside their lengths", ...
std::expected<std::vector<BundledFrame>, std::string> parse_bundle(std::string_view message);

}  // namespace fayin::stream
