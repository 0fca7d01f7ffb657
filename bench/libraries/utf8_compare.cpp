// fayin::text::decode_utf8 (server/text/utf8.cpp) against utfcpp 3.2.3 (libutfcpp-dev).
//   utf8_compare strict            every string of 1-3 bytes and every 4-byte string with a lead byte F0-FF:
//                                  same accept/reject, same first bad byte, same code points (complete: each
//                                  decoder decides a sequence from its at most 4 bytes and where the input ends)
//   utf8_compare time FILE [REPS]  decode (and re-encode) FILE, median of REPS
// Built by hand with server/text/utf8.cpp (docs/libraries.md); not part of the CMake build.
#include <utf8.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "text/utf8.hpp"

namespace {

using fayin::text::CodePoint;
using Decoded = std::expected<std::vector<CodePoint>, std::size_t>;

// utfcpp through its public checked API: utf8::next throws at the first bad sequence and leaves the iterator there.
Decoded utfcpp_checked(std::string_view s) {
  std::vector<CodePoint> out;
  out.reserve(s.size());
  auto it = s.begin();
  try {
    while (it != s.end()) {
      const auto start = it;
      const char32_t c = utf8::next(it, s.end());
      out.push_back({c, static_cast<std::size_t>(start - s.begin()), static_cast<std::size_t>(it - start)});
    }
  } catch (const utf8::exception&) { return std::unexpected(static_cast<std::size_t>(it - s.begin())); }
  return out;
}

// utfcpp's public two-pass form: find_invalid, then the unchecked decoder.
Decoded utfcpp_two_pass(std::string_view s) {
  const auto bad = utf8::find_invalid(s.begin(), s.end());
  if (bad != s.end()) return std::unexpected(static_cast<std::size_t>(bad - s.begin()));
  std::vector<CodePoint> out;
  out.reserve(s.size());
  for (auto it = s.begin(); it != s.end();) {
    const auto start = it;
    const char32_t c = utf8::unchecked::next(it);
    out.push_back({c, static_cast<std::size_t>(start - s.begin()), static_cast<std::size_t>(it - start)});
  }
  return out;
}

bool same(const Decoded& a, const Decoded& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return a.error() == b.error();
  if (a->size() != b->size()) return false;
  for (std::size_t i = 0; i < a->size(); ++i)
    if ((*a)[i].value != (*b)[i].value || (*a)[i].byte_offset != (*b)[i].byte_offset || (*a)[i].byte_length != (*b)[i].byte_length)
      return false;
  return true;
}

struct Tally {
  unsigned long long strings = 0, accepted = 0, differ = 0;
};

void check(std::string_view s, Tally& t) {
  const Decoded ours = fayin::text::decode_utf8(s);
  t.strings++;
  t.accepted += ours.has_value();
  if (same(ours, utfcpp_checked(s)) && same(ours, utfcpp_two_pass(s))) return;
  if (t.differ++ < 20) {
    std::printf("  differ on");
    for (unsigned char c : s) std::printf(" %02X", c);
    std::printf("\n");
  }
}

// Named classes the brief asks about, each with what both decoders say.
void named_cases() {
  struct Named {
    const char* what;
    std::string bytes;
  };
  const Named cases[] = {
      {"overlong '/' (C0 AF)", "\xC0\xAF"},
      {"overlong NUL (C0 80)", "\xC0\x80"},
      {"overlong U+07FF in 3 bytes (E0 9F BF)", "\xE0\x9F\xBF"},
      {"overlong U+FFFF in 4 bytes (F0 8F BF BF)", "\xF0\x8F\xBF\xBF"},
      {"surrogate U+D800 (ED A0 80)", "\xED\xA0\x80"},
      {"surrogate U+DFFF (ED BF BF)", "\xED\xBF\xBF"},
      {"surrogate pair as CESU-8 (ED A0 BD ED B8 80)", "\xED\xA0\xBD\xED\xB8\x80"},
      {"U+110000 (F4 90 80 80)", "\xF4\x90\x80\x80"},
      {"F5 lead (F5 80 80 80)", "\xF5\x80\x80\x80"},
      {"5-byte form (F8 88 80 80 80)", "\xF8\x88\x80\x80\x80"},
      {"truncated Hanzi (E4 B8)", "\xE4\xB8"},
      {"truncated 4-byte (F0 A0 80)", "\xF0\xA0\x80"},
      {"Hanzi then stray continuation (E4 B8 AD 80)", "\xE4\xB8\xAD\x80"},
      {"U+10FFFF (F4 8F BF BF), valid", "\xF4\x8F\xBF\xBF"},
      {"U+20000 (F0 A0 80 80), valid", "\xF0\xA0\x80\x80"},
  };
  for (const Named& c : cases) {
    const Decoded a = fayin::text::decode_utf8(c.bytes), b = utfcpp_checked(c.bytes);
    auto say = [](const Decoded& d) { return d ? std::string("valid") : "invalid at byte " + std::to_string(d.error()); };
    std::printf("  %-46s fayin: %-18s utfcpp: %s\n", c.what, say(a).c_str(), say(b).c_str());
  }
}

int run_strict() {
  named_cases();
  Tally t;
  std::string s;
  for (int n = 1; n <= 3; ++n) {
    s.assign(static_cast<std::size_t>(n), '\0');
    const unsigned long long total = 1ULL << (8 * n);
    for (unsigned long long v = 0; v < total; ++v) {
      for (int k = 0; k < n; ++k) s[static_cast<std::size_t>(k)] = static_cast<char>((v >> (8 * k)) & 0xFF);
      check(s, t);
    }
  }
  s.assign(4, '\0');
  for (unsigned lead = 0xF0; lead <= 0xFF; ++lead)
    for (unsigned long long v = 0; v < (1ULL << 24); ++v) {
      s[0] = static_cast<char>(lead);
      for (int k = 0; k < 3; ++k) s[static_cast<std::size_t>(k + 1)] = static_cast<char>((v >> (8 * k)) & 0xFF);
      check(s, t);
    }
  std::printf("%llu strings, fayin accepts %llu, %llu where fayin and utfcpp differ (accept/reject, first bad byte or code points)\n",
              t.strings, t.accepted, t.differ);
  return t.differ != 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <typename F>
void timed(const char* what, int reps, double mb, F&& f) {
  std::vector<double> t;
  std::size_t sink = f();
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    sink += f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const double m = median(t);
  std::printf("  %-40s median %7.2f ms  min %7.2f ms  %6.0f MB/s  (%d runs, %zu)\n", what, m, *std::min_element(t.begin(), t.end()),
              mb / (m / 1000.0), reps, sink % 10);
}

int run_time(const std::string& path, int reps) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const Decoded ours = fayin::text::decode_utf8(text);
  if (!ours) {
    std::printf("%s: invalid UTF-8 at byte %zu\n", path.c_str(), ours.error());
    return 1;
  }
  std::size_t hanzi = 0;
  for (const CodePoint& c : *ours) hanzi += (c.value >= 0x3400 && c.value <= 0x9FFF) || (c.value >= 0x20000 && c.value <= 0x3FFFF);
  const double mb = static_cast<double>(text.size()) / 1e6;
  std::printf("%s: %zu bytes, %zu code points, %zu Hanzi; same decoding from utfcpp: %s\n", path.c_str(), text.size(), ours->size(), hanzi,
              same(ours, utfcpp_checked(text)) && same(ours, utfcpp_two_pass(text)) ? "yes" : "NO");
  timed("decode: fayin::text::decode_utf8", reps, mb, [&] { return fayin::text::decode_utf8(text)->size(); });
  timed("decode: utfcpp utf8::next (checked)", reps, mb, [&] { return utfcpp_checked(text)->size(); });
  timed("decode: utfcpp find_invalid + unchecked", reps, mb, [&] { return utfcpp_two_pass(text)->size(); });
  timed("validate only: utf8::find_invalid", reps, mb,
        [&] { return static_cast<std::size_t>(utf8::find_invalid(text.begin(), text.end()) - text.begin()); });
  timed("encode: fayin::text::append_utf8", reps, mb, [&] {
    std::string out;
    out.reserve(text.size());
    for (const CodePoint& c : *ours) fayin::text::append_utf8(c.value, out);
    return out.size();
  });
  timed("encode: utf8::append (checked)", reps, mb, [&] {
    std::string out;
    out.reserve(text.size());
    for (const CodePoint& c : *ours) utf8::append(c.value, std::back_inserter(out));
    return out.size();
  });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "strict") return run_strict();
  if (mode == "time" && argc > 2) return run_time(argv[2], argc > 3 ? std::atoi(argv[3]) : 21);
  std::fprintf(stderr, "usage: utf8_compare strict | time FILE [REPS]\n");
  return 2;
}
