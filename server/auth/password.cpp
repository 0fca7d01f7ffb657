#include "auth/password.hpp"

#include <sodium.h>

#include "auth/random.hpp"
#include "text/utf8.hpp"

namespace fayin::auth {
namespace {

// argon2id with libsodium's "interactive" limits (2 passes over 64 MiB, ~0.1 s here): the server runs on
// one small machine and holds the store's lock while it verifies, so the "moderate" limits (256 MiB,
// ~0.7 s) would make every sign-in a stall and a few parallel ones a memory exhaustion. Offline guessing
// stays expensive through the 12-character minimum; online guessing is bounded by the rate limits.
constexpr unsigned long long kOpsLimit = crypto_pwhash_OPSLIMIT_INTERACTIVE;
constexpr std::size_t kMemLimit = crypto_pwhash_MEMLIMIT_INTERACTIVE;

}  // namespace

std::expected<void, AuthError> check_password(std::string_view password) {
  if (password.size() > kMaxPasswordBytes)
    return std::unexpected(AuthError{AuthError::Kind::bad_input, "password: " + std::to_string(password.size()) + " bytes, at most " +
                                                                     std::to_string(kMaxPasswordBytes) + " are allowed"});
  auto code_points = text::decode_utf8(password);
  if (!code_points)
    return std::unexpected(
        AuthError{AuthError::Kind::bad_input, "password: not valid UTF-8 at byte " + std::to_string(code_points.error())});
  const std::size_t length = code_points->size();
  if (length < kMinPasswordLength)
    return std::unexpected(AuthError{AuthError::Kind::bad_input, "password: " + std::to_string(length) +
                                                                     (length == 1 ? " character" : " characters") + ", at least " +
                                                                     std::to_string(kMinPasswordLength) + " are required"});
  return {};
}

std::expected<std::string, AuthError> hash_password(std::string_view password) {
  ensure_sodium();
  char hash[crypto_pwhash_STRBYTES];
  if (crypto_pwhash_str_alg(hash, password.data(), password.size(), kOpsLimit, kMemLimit, crypto_pwhash_ALG_ARGON2ID13) != 0)
    return std::unexpected(AuthError{AuthError::Kind::failure, "password: hashing failed (out of memory)"});
  return std::string(hash);
}

bool verify_password(std::string_view hash, std::string_view password) {
  ensure_sodium();
  if (hash.size() >= crypto_pwhash_STRBYTES) return false;
  const std::string terminated(hash);  // libsodium reads the hash up to its NUL
  return crypto_pwhash_str_verify(terminated.c_str(), password.data(), password.size()) == 0;
}

bool needs_rehash(std::string_view hash) {
  ensure_sodium();
  const std::string terminated(hash);
  // 1: other parameters; -1: not a hash of the current algorithm (also worth replacing).
  return crypto_pwhash_str_needs_rehash(terminated.c_str(), kOpsLimit, kMemLimit) != 0;
}

std::string random_password() { return random_string(kOneTimePasswordAlphabet, kOneTimePasswordLength); }

}  // namespace fayin::auth
