#include "text/utf8.hpp"

namespace fayin::text {
namespace {

constexpr char32_t kMaxCodePoint = 0x10FFFF;

bool is_continuation(unsigned char byte) { return (byte & 0xC0U) == 0x80U; }

bool is_surrogate(char32_t c) { return c >= 0xD800 && c <= 0xDFFF; }

// The smallest code point that needs `length` bytes; anything below it is an overlong form.
constexpr char32_t kMinimumForLength[5] = {0, 0, 0x80, 0x800, 0x10000};

}  // namespace

std::expected<std::vector<CodePoint>, std::size_t> decode_utf8(std::string_view utf8) {
  std::vector<CodePoint> out;
  out.reserve(utf8.size());
  std::size_t i = 0;
  while (i < utf8.size()) {
    const auto lead = static_cast<unsigned char>(utf8[i]);
    std::size_t length = 0;
    char32_t value = 0;
    if (lead < 0x80U) {
      length = 1;
      value = lead;
    } else if ((lead & 0xE0U) == 0xC0U) {
      length = 2;
      value = lead & 0x1FU;
    } else if ((lead & 0xF0U) == 0xE0U) {
      length = 3;
      value = lead & 0x0FU;
    } else if ((lead & 0xF8U) == 0xF0U) {
      length = 4;
      value = lead & 0x07U;
    } else {
      return std::unexpected(i);
    }
    if (i + length > utf8.size()) return std::unexpected(i);
    for (std::size_t k = 1; k < length; ++k) {
      const auto byte = static_cast<unsigned char>(utf8[i + k]);
      if (!is_continuation(byte)) return std::unexpected(i);
      value = (value << 6U) | (byte & 0x3FU);
    }
    if (value < kMinimumForLength[length] || is_surrogate(value) || value > kMaxCodePoint) { return std::unexpected(i); }
    out.push_back({value, i, length});
    i += length;
  }
  return out;
}

void append_utf8(char32_t c, std::string& out) {
  if (c < 0x80) {
    out.push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out.push_back(static_cast<char>(0xC0U | (c >> 6U)));
    out.push_back(static_cast<char>(0x80U | (c & 0x3FU)));
  } else if (c < 0x10000) {
    out.push_back(static_cast<char>(0xE0U | (c >> 12U)));
    out.push_back(static_cast<char>(0x80U | ((c >> 6U) & 0x3FU)));
    out.push_back(static_cast<char>(0x80U | (c & 0x3FU)));
  } else {
    out.push_back(static_cast<char>(0xF0U | (c >> 18U)));
    out.push_back(static_cast<char>(0x80U | ((c >> 12U) & 0x3FU)));
    out.push_back(static_cast<char>(0x80U | ((c >> 6U) & 0x3FU)));
    out.push_back(static_cast<char>(0x80U | (c & 0x3FU)));
  }
}

std::string to_utf8(char32_t code_point) {
  std::string out;
  append_utf8(code_point, out);
  return out;
}

}  // namespace fayin::text
