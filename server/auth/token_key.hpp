#pragma once
// The key of the hashes the store keeps of session tokens, child codes and room invites (auth/token.hpp): 32
// random bytes in a file beside the database ("fayin.db" -> "fayin.db.key"), created with mode 0600 at the first
// start, so that a copy of the database alone (a stolen backup) lets nobody test a guessed child code offline.
// No libsodium in this header.
#include <expected>
#include <filesystem>
#include <string>

namespace fayin::auth {

// The key file of the database at db_path: db_path with ".key" appended.
std::filesystem::path token_key_path(const std::filesystem::path& db_path);

struct TokenKeyLoaded {
  std::filesystem::path path;
  bool created = false;  // the file was made now: every hash stored before it was unkeyed or of another key
};

// Reads the key file of db_path, or creates it (mode 0600, O_EXCL) when it is missing, and makes it the key of
// token_hash() for this process. Errors name the file: a key file of the wrong size, one that others may read,
// or one that cannot be read or written.
std::expected<TokenKeyLoaded, std::string> load_token_key(const std::filesystem::path& db_path);

}  // namespace fayin::auth
