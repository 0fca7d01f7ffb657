#include "stream/wire.hpp"

#include "stream/little_endian.hpp"

#include <cstring>
#include <stdexcept>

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

std::string bundle_header(std::span<const BundleEntry> entries) {
  if (entries.size() < 2 || entries.size() > kMaxBundleFrames)
    throw std::invalid_argument("bundle_header: " + std::to_string(entries.size()) + " frames (a bundle holds 2 to 65,535)");
  std::string out(kBundleHeaderBytes + kBundleEntryBytes * entries.size(), '\0');
  std::memcpy(out.data(), kBundleMagic, sizeof kBundleMagic);
  put_at<std::uint8_t>(out, 4, kBundleVersion);
  put_at<std::uint16_t>(out, 6, static_cast<std::uint16_t>(entries.size()));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    put_at<std::uint32_t>(out, kBundleHeaderBytes + kBundleEntryBytes * i, entries[i].bytes);
    put_at<std::uint32_t>(out, kBundleHeaderBytes + kBundleEntryBytes * i + 4, entries[i].wait_us);
  }
  return out;
}

bool is_bundle(std::string_view m) {
  return m.size() >= sizeof kBundleMagic && std::memcmp(m.data(), kBundleMagic, sizeof kBundleMagic) == 0;
}

std::expected<std::vector<BundledFrame>, std::string> parse_bundle(std::string_view m) {
  if (m.size() < kBundleHeaderBytes)
    return std::unexpected("bundle: " + std::to_string(m.size()) + " bytes, shorter than its " + std::to_string(kBundleHeaderBytes) +
                           "-byte header");
  if (!is_bundle(m)) return std::unexpected("bundle: bad magic");
  if (get_at<std::uint8_t>(m, 4) != kBundleVersion)
    return std::unexpected("bundle: version " + std::to_string(get_at<std::uint8_t>(m, 4)) + ", this reader knows " +
                           std::to_string(kBundleVersion));
  const std::size_t n = get_at<std::uint16_t>(m, 6);
  if (n < 2) return std::unexpected("bundle: " + std::to_string(n) + " frames (at least 2)");
  std::size_t at = kBundleHeaderBytes + kBundleEntryBytes * n;
  if (at > m.size())
    return std::unexpected("bundle: " + std::to_string(n) + " frames, but " + std::to_string(m.size()) + " bytes end inside their lengths");
  std::vector<BundledFrame> frames(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t bytes = get_at<std::uint32_t>(m, kBundleHeaderBytes + kBundleEntryBytes * i);
    if (bytes > m.size() - at)
      return std::unexpected("bundle: frame " + std::to_string(i) + " of " + std::to_string(n) + " runs past the message");
    frames[i] = {m.substr(at, bytes), get_at<std::uint32_t>(m, kBundleHeaderBytes + kBundleEntryBytes * i + 4)};
    at += bytes;
  }
  if (at != m.size()) return std::unexpected("bundle: " + std::to_string(m.size() - at) + " bytes after the last frame");
  return frames;
}

}  // namespace fayin::stream
