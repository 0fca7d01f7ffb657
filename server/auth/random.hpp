#pragma once
// libsodium's initialization and uniform random strings; internal to fayin_auth (includes no libsodium).
#include <cstddef>
#include <string>
#include <string_view>

namespace fayin::auth {

// Initializes libsodium once per process (std::call_once); aborts when the system has no random source,
// because no password, token or code could then be made safely.
void ensure_sodium();

// length characters drawn uniformly (rejection sampling, no modulo bias) from alphabet (at most 256
// distinct characters) with randombytes_buf.
std::string random_string(std::string_view alphabet, std::size_t length);

}  // namespace fayin::auth
