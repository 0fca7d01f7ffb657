#pragma once
// Session tokens: 256 random bits the client holds (in a cookie); the store keeps only their hash, so a
// copy of the database signs nobody in.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace fayin::auth {

inline constexpr std::size_t kTokenBytes = 32;
inline constexpr std::size_t kTokenLength = 43;      // base64url of 32 bytes, no padding
inline constexpr std::size_t kTokenHashLength = 64;  // hex of a 32-byte BLAKE2b

// kTokenBytes from randombytes_buf as URL-safe base64 without padding ([A-Za-z0-9_-]{43}).
std::string new_token();

inline constexpr std::size_t kTokenKeyBytes = 32;  // crypto_generichash_KEYBYTES
using TokenKey = std::array<unsigned char, kTokenKeyBytes>;

// Lower-case hex of the 32-byte crypto_generichash (BLAKE2b) of token, keyed with the process's token key once
// set_token_key has been called (the server does at start: auth/token_key.hpp), unkeyed before: the key sessions,
// child codes and room invites are stored by. A fast hash suffices for a 256-bit token; a child code has only 39.6
// bits, which the key protects: without it, a copy of the store is no oracle to test guesses against.
std::string token_hash(std::string_view token);

// Makes key the key of every later token_hash in this process (thread-safe; called once at start).
void set_token_key(const TokenKey& key);

}  // namespace fayin::auth
