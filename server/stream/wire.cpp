#include "stream/wire.hpp"

#include "stream/little_endian.hpp"

#include <cstring>

namespace fayin::stream {

std::string frame_message(const FrameHeader& h, std::string_view payload) {
  std::string out(kFrameHeaderBytes + payload.size(), '\0');
  std::memcpy(out.data(), kFrameMagic, sizeof kFrameMagic);
  put_at<std::uint8_t>(out, 4, kWireVersion);
  put_at<std::uint8_t>(out, 5, h.flags);
  put_at<std::uint16_t>(out, 6, static_cast<std::uint16_t>(kFrameHeaderBytes));
  put_at<std::uint64_t>(out, 8, h.clip_key);
  put_at<std::uint32_t>(out, 16, h.frame_index);
  put_at<std::uint32_t>(out, 20, h.time_us);
  put_at<float>(out, 24, h.jaw_angle_rad);
  put_at<std::uint32_t>(out, 28, h.vertex_count);
  put_at<std::uint64_t>(out, 32, h.palate_contacts);
  std::memcpy(out.data() + kFrameHeaderBytes, payload.data(), payload.size());
  return out;
}

std::expected<ParsedFrame, std::string> parse_frame_message(std::string_view m) {
  if (m.size() < kMinFrameHeaderBytes)
    return std::unexpected("frame: " + std::to_string(m.size()) + " bytes, shorter than its " + std::to_string(kMinFrameHeaderBytes) +
                           "-byte header");
  if (std::memcmp(m.data(), kFrameMagic, sizeof kFrameMagic) != 0) return std::unexpected("frame: bad magic");
  if (get_at<std::uint8_t>(m, 4) != kWireVersion)
    return std::unexpected("frame: version " + std::to_string(get_at<std::uint8_t>(m, 4)) + ", this reader knows " +
                           std::to_string(kWireVersion));
  const std::size_t header_bytes = get_at<std::uint16_t>(m, 6);
  if (header_bytes < kMinFrameHeaderBytes || header_bytes > m.size())
    return std::unexpected("frame: header size " + std::to_string(header_bytes) + " out of range");
  ParsedFrame f;
  f.header.flags = get_at<std::uint8_t>(m, 5);
  f.header.clip_key = get_at<std::uint64_t>(m, 8);
  f.header.frame_index = get_at<std::uint32_t>(m, 16);
  f.header.time_us = get_at<std::uint32_t>(m, 20);
  f.header.jaw_angle_rad = get_at<float>(m, 24);
  f.header.vertex_count = get_at<std::uint32_t>(m, 28);
  if (header_bytes >= 40) f.header.palate_contacts = get_at<std::uint64_t>(m, 32);
  f.payload = m.substr(header_bytes);
  return f;
}

}  // namespace fayin::stream
