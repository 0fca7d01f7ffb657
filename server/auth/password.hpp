#pragma once
// Staff passwords: the length rule, argon2id hashes in libsodium's crypto_pwhash_str format ("$argon2id$..."),
// and one-time passwords. No libsodium in this header.
#include <cstddef>
#include <expected>
#include <string>
#include <string_view>

#include "auth/auth_error.hpp"

namespace fayin::auth {

// Counted in Unicode code points, so that twelve Chinese characters are as long as twelve letters.
inline constexpr std::size_t kMinPasswordLength = 12;
// A bound on what is hashed at all (argon2 pre-hashes, but a megabyte body should not reach it).
inline constexpr std::size_t kMaxPasswordBytes = 1024;
// One-time passwords: characters of kOneTimePasswordAlphabet (no 0 O o 1 I i l L), about 5.75 bits each.
inline constexpr std::size_t kOneTimePasswordLength = 20;
inline constexpr std::string_view kOneTimePasswordAlphabet = "23456789ABCDEFGHJKMNPQRSTUVWXYZabcdefghjkmnpqrstuvwxyz";

// Refuses a password that is not UTF-8, shorter than kMinPasswordLength code points or longer than
// kMaxPasswordBytes: "password: 9 characters, at least 12 are required".
std::expected<void, AuthError> check_password(std::string_view password);

// An argon2id hash with a fresh random salt ("$argon2id$v=19$m=65536,t=2,p=1$..."); failure when the
// machine cannot spare the memory. Does not apply check_password (a one-time password passes it anyway).
std::expected<std::string, AuthError> hash_password(std::string_view password);

// Whether password matches hash (in constant time for a given hash); false for a malformed hash.
bool verify_password(std::string_view hash, std::string_view password);

// Whether hash was made with other parameters than hash_password uses now (rehash at the next sign-in).
bool needs_rehash(std::string_view hash);

// kOneTimePasswordLength characters of kOneTimePasswordAlphabet from randombytes_buf.
std::string random_password();

}  // namespace fayin::auth
