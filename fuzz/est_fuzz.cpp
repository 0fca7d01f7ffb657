// EST track files (ema/est_track.hpp), ascii and binary in either byte order, and MOCHA's headerless ascii
// columns; each track that reads is printed back (est_ascii) and turned into raw channels as the import does.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ema/est_track.hpp"
#include "ema/raw_recording.hpp"

namespace {

void use(const fayin::ema::EstTrack& track) {
  (void)fayin::ema::est_ascii(track);
  (void)fayin::ema::raw_from_est(track, "fuzz.est");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  if (auto track = fayin::ema::read_est_track(bytes, "fuzz.est")) use(*track);
  // MOCHA-TIMIT's column order for a few coils, one of them unused.
  static const std::vector<std::string> columns = {"ui_x", "ui_y", "tt_x", "tt_y", "****", "****"};
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (auto track = fayin::ema::read_est_columns(text, "fuzz.ema", columns)) use(*track);
  return 0;
}
