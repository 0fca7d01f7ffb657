#include "auth/token_key.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "auth/random.hpp"
#include "auth/token.hpp"

namespace fayin::auth {
namespace {

constexpr mode_t kKeyFileMode = 0600;

std::string failure(const std::filesystem::path& path, std::string_view what) {
  return "token key " + path.string() + ": " + std::string(what);
}

std::expected<TokenKey, std::string> read_key(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return std::unexpected(failure(path, std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return std::unexpected(failure(path, "not a regular file"));
  }
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    return std::unexpected(failure(path, "readable by others than its owner (chmod 0600 it)"));
  }
  std::array<unsigned char, kTokenKeyBytes + 1> bytes{};  // one more, to see a longer file
  const ssize_t n = ::read(fd, bytes.data(), bytes.size());
  ::close(fd);
  TokenKey key{};
  std::copy_n(bytes.begin(), key.size(), key.begin());
  sodium_memzero(bytes.data(), bytes.size());
  if (n != static_cast<ssize_t>(key.size()))
    return std::unexpected(failure(path, "must hold exactly " + std::to_string(key.size()) + " bytes"));
  return key;
}

std::expected<TokenKey, std::string> create_key(const std::filesystem::path& path) {
  ensure_sodium();
  TokenKey key{};
  randombytes_buf(key.data(), key.size());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, kKeyFileMode);
  if (fd < 0) return std::unexpected(failure(path, std::strerror(errno)));
  const bool written = ::write(fd, key.data(), key.size()) == static_cast<ssize_t>(key.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!written) {
    ::unlink(path.c_str());
    return std::unexpected(failure(path, "could not be written"));
  }
  return key;
}

}  // namespace

std::filesystem::path token_key_path(const std::filesystem::path& db_path) {
  std::filesystem::path path = db_path;
  path += ".key";
  return path;
}

std::expected<TokenKeyLoaded, std::string> load_token_key(const std::filesystem::path& db_path) {
  TokenKeyLoaded loaded{token_key_path(db_path), false};
  std::error_code ec;
  const bool exists = std::filesystem::exists(std::filesystem::symlink_status(loaded.path, ec));
  auto key = exists ? read_key(loaded.path) : create_key(loaded.path);
  if (!key) return std::unexpected(key.error());
  set_token_key(*key);
  sodium_memzero(key->data(), key->size());
  loaded.created = !exists;
  return loaded;
}

}  // namespace fayin::auth
