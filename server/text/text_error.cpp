#include "text/text_error.hpp"

#include <cstdio>

#include "text/utf8.hpp"

namespace fayin::text {
namespace {

// Characters that would change how a terminal or log shows the line: C0/C1 controls, DEL, and the
// bidirectional overrides and isolates.
bool is_unsafe(char32_t c) { return c < 0x20 || (c >= 0x7f && c < 0xa0) || (c >= 0x202a && c <= 0x202e) || (c >= 0x2066 && c <= 0x2069); }

// The token as it can be printed on one line: unsafe characters as U+XXXX, invalid bytes as \xNN.
std::string printable(std::string_view token) {
  const auto decoded = decode_utf8(token);
  std::string out;
  char buf[16];
  if (!decoded) {
    for (unsigned char c : token) {
      if (c >= 0x20 && c < 0x7f) {
        out.push_back(static_cast<char>(c));
        continue;
      }
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
    return out;
  }
  for (const CodePoint& cp : *decoded) {
    if (!is_unsafe(cp.value)) {
      append_utf8(cp.value, out);
      continue;
    }
    std::snprintf(buf, sizeof buf, "U+%04X", static_cast<unsigned>(cp.value));
    out += buf;
  }
  return out;
}

}  // namespace

std::string format_error(const TextError& error) {
  return "text: \"" + printable(error.token) + "\" at column " + std::to_string(error.column) + ": " + error.message;
}

}  // namespace fayin::text
