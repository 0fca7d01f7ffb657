// Carstens .pos files (ema/carstens_pos.hpp): the AG500 reader (headerless float32 frames) and the AG501 reader
// (a text header whose second line is its length) on the same bytes, then what the import does with a file that
// read: the artk text export and the raw channels.
#include <cstddef>
#include <cstdint>
#include <span>

#include "ema/carstens_pos.hpp"
#include "ema/raw_recording.hpp"

namespace {

void use(const fayin::ema::PosData& pos) {
  // Both walk every value through PosData::value(), which trusts channels and values.size().
  (void)fayin::ema::pos_text_export(pos);
  (void)fayin::ema::raw_from_pos(pos, "fuzz.pos");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  if (auto pos = fayin::ema::read_ag501_pos(bytes, "fuzz.pos")) use(*pos);
  if (size <= 64 * 1024)  // an AG500 file is any multiple of 336 bytes: keep the export of big inputs cheap
    if (auto pos = fayin::ema::read_ag500_pos(bytes, "fuzz.pos")) use(*pos);
  return 0;
}
