// Haskins / MVIEW .mat files (ema/mview.hpp). libmatio reads only from a path, so each input is written to a
// memory file (memfd) and read through /proc/self/fd; nothing touches the disk.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ema/mview.hpp"

namespace {

struct MemoryFile {
  int fd = -1;
  std::string path;
  MemoryFile() {
    fd = memfd_create("mview_fuzz.mat", 0);
    if (fd < 0) {
      std::perror("mview_fuzz: memfd_create");
      std::abort();
    }
    path = "/proc/self/fd/" + std::to_string(fd);
  }
  void write(const std::uint8_t* data, std::size_t size) const {
    if (ftruncate(fd, 0) != 0 || (size > 0 && pwrite(fd, data, size, 0) != static_cast<ssize_t>(size))) {
      std::perror("mview_fuzz: writing the memory file");
      std::abort();
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const MemoryFile file;
  file.write(data, size);
  (void)fayin::ema::read_mview(file.path);
  return 0;
}
