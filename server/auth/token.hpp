#pragma once
// Session tokens: 256 random bits the client holds (in a cookie); the store keeps only their hash, so a
// copy of the database signs nobody in.
#include <cstddef>
#include <string>
#include <string_view>

namespace fayin::auth {

inline constexpr std::size_t kTokenBytes = 32;
inline constexpr std::size_t kTokenLength = 43;      // base64url of 32 bytes, no padding
inline constexpr std::size_t kTokenHashLength = 64;  // hex of a 32-byte BLAKE2b

// kTokenBytes from randombytes_buf as URL-safe base64 without padding ([A-Za-z0-9_-]{43}).
std::string new_token();

// Lower-case hex of the 32-byte crypto_generichash (BLAKE2b) of token: the key sessions are stored by.
// A fast hash suffices because the token has 256 bits of entropy (nothing to guess offline).
std::string token_hash(std::string_view token);

}  // namespace fayin::auth
