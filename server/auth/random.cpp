#include "auth/random.hpp"

#include <sodium.h>

#include <array>
#include <cassert>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace fayin::auth {

void ensure_sodium() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (sodium_init() < 0) {
      std::fputs("fayin: libsodium could not be initialized (no random source)\n", stderr);
      std::abort();
    }
  });
}

std::string random_string(std::string_view alphabet, std::size_t length) {
  assert(!alphabet.empty() && alphabet.size() <= 256);
  ensure_sodium();
  const std::size_t n = alphabet.size();
  // Bytes at or above the largest multiple of n would favour the first characters: they are drawn again.
  const std::size_t limit = 256 - 256 % n;
  std::string out;
  out.reserve(length);
  std::array<unsigned char, 64> bytes{};
  while (out.size() < length) {
    randombytes_buf(bytes.data(), bytes.size());
    for (unsigned char b : bytes) {
      if (b >= limit) continue;
      out.push_back(alphabet[b % n]);
      if (out.size() == length) break;
    }
  }
  return out;
}

}  // namespace fayin::auth
