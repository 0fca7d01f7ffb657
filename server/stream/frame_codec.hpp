#pragma once
// One frame's payload as the bytes a viewer decodes (frame version 3, DESIGN §4, docs/streaming.md "Payload"):
// the frame's drivers (basis.hpp: what the viewer predicts the DFFD parts from) and, per streamed part whose
// residuals are not all zero (a keyframe) or changed since the frame before (a delta), a block of them as 16-bit
// values (x, y, z and a zero pad, 8 bytes per vertex): the residuals themselves plus kDeltaBias in a keyframe,
// their wrapping differences from the previous frame's plus kDeltaBias in a delta, compressed with
// meshoptimizer's vertex codec, which the npm meshoptimizer decoder reads in the browser. A part the drivers
// predict exactly (the face and the lips: X0 + W·ΔP is their whole deformation) never sends a block.
#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>
#include <string>
#include <string_view>

#include "stream/basis.hpp"
#include "stream/head_model.hpp"

namespace fayin::stream {

inline constexpr std::size_t kCodesPerVertex = 4;  // x, y, z, 0
inline constexpr std::size_t kVertexStride = kCodesPerVertex * sizeof(std::uint16_t);
// Added to every value of a block (modulo 2^16): a small value of either sign then has a zero high byte, where
// -1 would be 0xffff. The codec compresses each byte of a vertex against the same byte of the vertex before, so
// neighbours a step apart in opposite directions do not differ in their high bytes (12 % fewer bytes per frame
// in version 2, docs/streaming.md). A still vertex's delta is kDeltaBias on every axis.
inline constexpr std::uint16_t kDeltaBias = 128;
// Streamed parts a frame's part mask can name (one bit each).
inline constexpr std::size_t kMaxStreamedParts = 8;

// residual holds #V x 4 values (layout order; basis.hpp residuals_of). previous is the frame before's for a
// delta, empty for a keyframe.
std::string encode_payload(const StreamLayout& layout, const Drivers& drivers, std::span<const std::uint16_t> residual,
                           std::span<const std::uint16_t> previous);

// Decodes a payload: a keyframe's residuals into residual (parts without a block get zeros), a delta's onto it
// (the previous frame's, in place; parts without a block keep theirs), and the frame's drivers. residual.size()
// must be layout.vertex_count x 4. Errors say what is wrong with the payload.
std::expected<void, std::string> decode_payload(std::string_view payload, bool keyframe, const StreamLayout& layout,
                                                std::span<std::uint16_t> residual, Drivers& drivers);

// One block: the meshopt vertex buffer of values (#V x 4), and back into out (its size is the vertex count x 4).
std::string encode_block(std::span<const std::uint16_t> values);
std::expected<void, std::string> decode_block(std::string_view block, std::span<std::uint16_t> out);

}  // namespace fayin::stream
