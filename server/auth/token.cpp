#include "auth/token.hpp"

#include <sodium.h>

#include <array>
#include <mutex>
#include <optional>

#include "auth/random.hpp"

namespace fayin::auth {

std::string new_token() {
  ensure_sodium();
  std::array<unsigned char, kTokenBytes> bytes{};
  randombytes_buf(bytes.data(), bytes.size());
  constexpr int kVariant = sodium_base64_VARIANT_URLSAFE_NO_PADDING;
  std::array<char, sodium_base64_ENCODED_LEN(kTokenBytes, kVariant)> text{};
  sodium_bin2base64(text.data(), text.size(), bytes.data(), bytes.size(), kVariant);
  sodium_memzero(bytes.data(), bytes.size());
  return std::string(text.data());
}

namespace {

std::mutex key_mutex;
std::optional<TokenKey> token_key;  // guarded by key_mutex

}  // namespace

void set_token_key(const TokenKey& key) {
  static_assert(kTokenKeyBytes >= crypto_generichash_KEYBYTES_MIN && kTokenKeyBytes <= crypto_generichash_KEYBYTES_MAX);
  const std::lock_guard lock(key_mutex);
  token_key = key;
}

std::string token_hash(std::string_view token) {
  ensure_sodium();
  TokenKey key{};
  bool keyed = false;
  {
    const std::lock_guard lock(key_mutex);
    if (token_key) {
      key = *token_key;
      keyed = true;
    }
  }
  std::array<unsigned char, 32> digest{};
  crypto_generichash(digest.data(), digest.size(), reinterpret_cast<const unsigned char*>(token.data()), token.size(),
                     keyed ? key.data() : nullptr, keyed ? key.size() : 0);
  sodium_memzero(key.data(), key.size());
  std::array<char, kTokenHashLength + 1> hex{};
  sodium_bin2hex(hex.data(), hex.size(), digest.data(), digest.size());
  return std::string(hex.data());
}

}  // namespace fayin::auth
