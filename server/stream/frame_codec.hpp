#pragma once
// One frame's quantized vertices as the bytes a viewer decodes (DESIGN §4, docs/streaming.md): 16-bit codes
// (x, y, z and a zero pad, 8 bytes per vertex), either the codes themselves (a keyframe) or their wrapping
// differences from the previous frame plus kDeltaBias (a delta), compressed with meshoptimizer's vertex codec,
// which the npm meshoptimizer decoder reads in the browser. Deltas of a mostly still head are mostly constant
// and compress to a few bits per vertex.
#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>
#include <string>
#include <string_view>

namespace fayin::stream {

inline constexpr std::size_t kCodesPerVertex = 4;  // x, y, z, 0
inline constexpr std::size_t kVertexStride = kCodesPerVertex * sizeof(std::uint16_t);
// Added to every value of a delta (modulo 2^16): a small difference of either sign then has a zero high byte, where
// -1 would be 0xffff. The codec compresses each byte of a vertex against the same byte of the vertex before, so
// neighbours that move a code apart in opposite directions no longer differ in their high bytes (12 % fewer
// bytes per frame on the default head, docs/streaming.md). A still vertex's delta is kDeltaBias on every axis.
inline constexpr std::uint16_t kDeltaBias = 128;

// codes holds #V x 4 values (x, y, z, 0 per vertex).
std::string encode_keyframe(std::span<const std::uint16_t> codes);
// codes and previous hold the same number of values; the payload carries codes - previous + kDeltaBias modulo 2^16.
std::string encode_delta(std::span<const std::uint16_t> codes, std::span<const std::uint16_t> previous);

// Decodes a keyframe payload into codes, or a delta payload onto codes (the previous frame's, in place).
// codes.size() / 4 is the vertex count the payload must hold. Errors say what is wrong with the payload.
std::expected<void, std::string> decode_keyframe(std::string_view payload, std::span<std::uint16_t> codes);
std::expected<void, std::string> apply_delta(std::string_view payload, std::span<std::uint16_t> codes);

}  // namespace fayin::stream
