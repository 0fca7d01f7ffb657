// Label files (ema/labels.hpp): the first byte picks the format (MOCHA .lab, xlabel, HTK, Praat TextGrid, Carstens
// tags) and, for a TextGrid, whether a tier is asked for by name; the rest is the file.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ema/labels.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fayin::ema::LabelFormat;
  if (size < 1) return 0;
  static constexpr LabelFormat kFormats[] = {LabelFormat::mocha_lab, LabelFormat::xlabel, LabelFormat::htk, LabelFormat::textgrid,
                                             LabelFormat::carstens_tags};
  const LabelFormat format = kFormats[data[0] % 5];
  const std::string_view tier = (data[0] & 0x80) != 0 ? "phones" : "";
  static const std::vector<std::string> pair_names = {"a", "zhi"};
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  (void)fayin::ema::read_labels(text, "fuzz.lab", format, tier, pair_names);
  return 0;
}
