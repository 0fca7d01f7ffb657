#include "stream/wire.hpp"

#include <bit>
#include <cstring>

namespace fayin::stream {
namespace {

static_assert(std::endian::native == std::endian::little, "the wire format is little-endian; so is this host");

template <class T>
void put(std::string& out, std::size_t offset, T value) {
  std::memcpy(out.data() + offset, &value, sizeof value);
}

template <class T>
T get(std::string_view in, std::size_t offset) {
  T value;
  std::memcpy(&value, in.data() + offset, sizeof value);
  return value;
}

}  // namespace

std::string frame_message(const FrameHeader& h, std::string_view payload) {
  std::string out(kFrameHeaderBytes + payload.size(), '\0');
  std::memcpy(out.data(), kFrameMagic, sizeof kFrameMagic);
  put<std::uint8_t>(out, 4, kWireVersion);
  put<std::uint8_t>(out, 5, h.flags);
  put<std::uint16_t>(out, 6, static_cast<std::uint16_t>(kFrameHeaderBytes));
  put<std::uint64_t>(out, 8, h.clip_key);
  put<std::uint32_t>(out, 16, h.frame_index);
  put<std::uint32_t>(out, 20, h.time_us);
  put<float>(out, 24, h.jaw_angle_rad);
  put<std::uint32_t>(out, 28, h.vertex_count);
  put<std::uint64_t>(out, 32, h.palate_contacts);
  std::memcpy(out.data() + kFrameHeaderBytes, payload.data(), payload.size());
  return out;
}

std::expected<ParsedFrame, std::string> parse_frame_message(std::string_view m) {
  if (m.size() < kMinFrameHeaderBytes)
    return std::unexpected("frame: " + std::to_string(m.size()) + " bytes, shorter than its " + std::to_string(kMinFrameHeaderBytes) +
                           "-byte header");
  if (std::memcmp(m.data(), kFrameMagic, sizeof kFrameMagic) != 0) return std::unexpected("frame: bad magic");
  if (get<std::uint8_t>(m, 4) != kWireVersion)
    return std::unexpected("frame: version " + std::to_string(get<std::uint8_t>(m, 4)) + ", this reader knows " +
                           std::to_string(kWireVersion));
  const std::size_t header_bytes = get<std::uint16_t>(m, 6);
  if (header_bytes < kMinFrameHeaderBytes || header_bytes > m.size())
    return std::unexpected("frame: header size " + std::to_string(header_bytes) + " out of range");
  ParsedFrame f;
  f.header.flags = get<std::uint8_t>(m, 5);
  f.header.clip_key = get<std::uint64_t>(m, 8);
  f.header.frame_index = get<std::uint32_t>(m, 16);
  f.header.time_us = get<std::uint32_t>(m, 20);
  f.header.jaw_angle_rad = get<float>(m, 24);
  f.header.vertex_count = get<std::uint32_t>(m, 28);
  if (header_bytes >= 40) f.header.palate_contacts = get<std::uint64_t>(m, 32);
  f.payload = m.substr(header_bytes);
  return f;
}

}  // namespace fayin::stream
