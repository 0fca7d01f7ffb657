#pragma once
// Bytes the API tests, the crash-safety test and the soak send or read back: a small valid WAV upload, and the
// base64 of an export's audio or a report's embedded picture. Header-only, no fayin library needed.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace fayin::testing {

// A 16-bit mono PCM WAV of 16 kHz with `samples` samples (a quiet ramp), as the records API accepts it:
// 44 bytes of header, then 2 bytes a sample.
inline std::string pcm16_wav(std::size_t samples) {
  const auto le = [](std::string& s, std::uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) s += static_cast<char>(v >> (8 * i) & 0xff);
  };
  std::string w = "RIFF";
  le(w, static_cast<std::uint32_t>(36 + samples * 2), 4);
  w += "WAVEfmt ";
  le(w, 16, 4);
  le(w, 1, 2);      // PCM
  le(w, 1, 2);      // mono
  le(w, 16000, 4);  // Hz
  le(w, 32000, 4);  // bytes per second
  le(w, 2, 2);      // block align
  le(w, 16, 2);     // bits
  w += "data";
  le(w, static_cast<std::uint32_t>(samples * 2), 4);
  for (std::size_t i = 0; i < samples; ++i) le(w, static_cast<std::uint32_t>(i % 200), 2);
  return w;
}

// Standard base64 (RFC 4648, '=' padding) decoded; "<bad base64>" for a character outside the alphabet.
inline std::string base64_decode(std::string_view text) {
  static constexpr std::string_view kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const auto at = kAlphabet.find(c);
    if (at == std::string_view::npos) return "<bad base64>";
    acc = acc << 6 | static_cast<std::uint32_t>(at);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>(acc >> bits & 0xff);
    }
  }
  return out;
}

}  // namespace fayin::testing
