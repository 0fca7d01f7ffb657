// Recording-session manifests (ema/manifest.hpp): JSON with a bounded depth, then every field checked.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ema/manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (auto manifest = fayin::ema::parse_manifest(text, "fuzz.json")) {
    for (const auto& silence : manifest->silence) (void)manifest->is_silence(silence);
    (void)fayin::ema::to_string(manifest->format);
  }
  return 0;
}
