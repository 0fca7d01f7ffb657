#include "stream/frame_codec.hpp"

#include "stream/little_endian.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cassert>
#include <cstring>
#include <vector>

namespace fayin::stream {
namespace {

// The payload's fixed part: the part mask (1 byte), the driver count (1), 2 zero bytes, the drivers.
constexpr std::size_t kDriversOffset = 4;
constexpr std::size_t kBlocksOffset = kDriversOffset + kDriverCount * 3 * sizeof(float);

}  // namespace

std::string encode_block(std::span<const std::uint16_t> values) {
  assert(values.size() % kCodesPerVertex == 0);
  const std::size_t count = values.size() / kCodesPerVertex;
  std::string out(meshopt_encodeVertexBufferBound(count, kVertexStride), '\0');
  const std::size_t size =
      meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(out.data()), out.size(), values.data(), count, kVertexStride);
  out.resize(size);
  return out;
}

std::expected<void, std::string> decode_block(std::string_view block, std::span<std::uint16_t> out) {
  if (out.size() % kCodesPerVertex != 0) return std::unexpected("frame: buffer is not whole vertices");
  const std::size_t count = out.size() / kCodesPerVertex;
  const int rc =
      meshopt_decodeVertexBuffer(out.data(), count, kVertexStride, reinterpret_cast<const unsigned char*>(block.data()), block.size());
  if (rc != 0)
    return std::unexpected("frame: block is not a meshopt vertex buffer of " + std::to_string(count) + " vertices (decoder error " +
                           std::to_string(rc) + ")");
  return {};
}

std::string encode_payload(const StreamLayout& layout, const Drivers& drivers, std::span<const std::uint16_t> residual,
                           std::span<const std::uint16_t> previous) {
  assert(layout.parts.size() <= kMaxStreamedParts);
  assert(residual.size() == std::size_t{layout.vertex_count} * kCodesPerVertex);
  assert(previous.empty() || previous.size() == residual.size());
  std::string out(kBlocksOffset, '\0');
  put_at<std::uint8_t>(out, 1, static_cast<std::uint8_t>(kDriverCount));
  for (std::size_t i = 0; i < drivers.size(); ++i) put_at<float>(out, kDriversOffset + i * sizeof(float), drivers[i]);
  std::uint8_t mask = 0;
  std::vector<std::uint16_t> values;
  for (std::size_t k = 0; k < layout.parts.size(); ++k) {
    const std::size_t first = std::size_t{layout.parts[k].first_vertex} * kCodesPerVertex;
    const std::size_t n = std::size_t{layout.parts[k].vertex_count} * kCodesPerVertex;
    const auto now = residual.subspan(first, n);
    values.assign(n, kDeltaBias);
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint16_t before = previous.empty() ? 0 : previous[first + i];
      any = any || now[i] != before;
      values[i] = static_cast<std::uint16_t>(now[i] - before + kDeltaBias);
    }
    if (!any) continue;
    mask = static_cast<std::uint8_t>(mask | (1u << k));
    const std::string block = encode_block(values);
    const std::size_t at = out.size();
    out.resize(at + sizeof(std::uint32_t));
    put_at<std::uint32_t>(out, at, static_cast<std::uint32_t>(block.size()));
    out += block;
  }
  put_at<std::uint8_t>(out, 0, mask);
  return out;
}

std::expected<void, std::string> decode_payload(std::string_view payload, bool keyframe, const StreamLayout& layout,
                                                std::span<std::uint16_t> residual, Drivers& drivers) {
  if (residual.size() != std::size_t{layout.vertex_count} * kCodesPerVertex)
    return std::unexpected("frame: residual buffer does not hold the layout's vertices");
  if (payload.size() < kBlocksOffset)
    return std::unexpected("frame: payload of " + std::to_string(payload.size()) + " bytes, shorter than its " +
                           std::to_string(kBlocksOffset) + "-byte drivers");
  const auto mask = get_at<std::uint8_t>(payload, 0);
  if (get_at<std::uint8_t>(payload, 1) != kDriverCount)
    return std::unexpected("frame: " + std::to_string(get_at<std::uint8_t>(payload, 1)) + " drivers, this reader knows " +
                           std::to_string(kDriverCount));
  if ((mask >> layout.parts.size()) != 0) return std::unexpected("frame: part mask names a part the layout does not have");
  for (std::size_t i = 0; i < drivers.size(); ++i) drivers[i] = get_at<float>(payload, kDriversOffset + i * sizeof(float));
  if (keyframe) std::ranges::fill(residual, 0);
  std::size_t at = kBlocksOffset;
  std::vector<std::uint16_t> values;
  for (std::size_t k = 0; k < layout.parts.size(); ++k) {
    if ((mask & (1u << k)) == 0) continue;
    if (payload.size() - at < sizeof(std::uint32_t)) return std::unexpected("frame: payload ends before part " + std::to_string(k));
    const std::size_t length = get_at<std::uint32_t>(payload, at);
    at += sizeof(std::uint32_t);
    if (length > payload.size() - at) return std::unexpected("frame: block of part " + std::to_string(k) + " runs past the payload");
    const std::size_t first = std::size_t{layout.parts[k].first_vertex} * kCodesPerVertex;
    values.resize(std::size_t{layout.parts[k].vertex_count} * kCodesPerVertex);
    if (auto ok = decode_block(payload.substr(at, length), values); !ok) return ok;
    at += length;
    for (std::size_t i = 0; i < values.size(); ++i)
      residual[first + i] = static_cast<std::uint16_t>(residual[first + i] + values[i] - kDeltaBias);
  }
  if (at != payload.size()) return std::unexpected("frame: " + std::to_string(payload.size() - at) + " bytes after the last block");
  return {};
}

}  // namespace fayin::stream
