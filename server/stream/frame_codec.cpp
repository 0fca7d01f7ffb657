#include "stream/frame_codec.hpp"

#include <meshoptimizer.h>

#include <cassert>
#include <vector>

namespace fayin::stream {
namespace {

std::string encode_vertices(std::span<const std::uint16_t> values) {
  assert(values.size() % kCodesPerVertex == 0);
  const std::size_t count = values.size() / kCodesPerVertex;
  std::string out(meshopt_encodeVertexBufferBound(count, kVertexStride), '\0');
  const std::size_t size =
      meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(out.data()), out.size(), values.data(), count, kVertexStride);
  out.resize(size);
  return out;
}

std::expected<void, std::string> decode_vertices(std::string_view payload, std::span<std::uint16_t> out) {
  if (out.size() % kCodesPerVertex != 0) return std::unexpected("frame: buffer is not whole vertices");
  const std::size_t count = out.size() / kCodesPerVertex;
  const int rc =
      meshopt_decodeVertexBuffer(out.data(), count, kVertexStride, reinterpret_cast<const unsigned char*>(payload.data()), payload.size());
  if (rc != 0)
    return std::unexpected("frame: payload is not a meshopt vertex buffer of " + std::to_string(count) + " vertices (decoder error " +
                           std::to_string(rc) + ")");
  return {};
}

}  // namespace

std::string encode_keyframe(std::span<const std::uint16_t> codes) { return encode_vertices(codes); }

std::string encode_delta(std::span<const std::uint16_t> codes, std::span<const std::uint16_t> previous) {
  assert(codes.size() == previous.size());
  std::vector<std::uint16_t> delta(codes.size());
  for (std::size_t i = 0; i < codes.size(); ++i) delta[i] = static_cast<std::uint16_t>(codes[i] - previous[i] + kDeltaBias);
  return encode_vertices(delta);
}

std::expected<void, std::string> decode_keyframe(std::string_view payload, std::span<std::uint16_t> codes) {
  return decode_vertices(payload, codes);
}

std::expected<void, std::string> apply_delta(std::string_view payload, std::span<std::uint16_t> codes) {
  std::vector<std::uint16_t> delta(codes.size());
  if (auto ok = decode_vertices(payload, delta); !ok) return ok;
  for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = static_cast<std::uint16_t>(codes[i] + delta[i] - kDeltaBias);
  return {};
}

}  // namespace fayin::stream
