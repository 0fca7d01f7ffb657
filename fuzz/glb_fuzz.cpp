// glTF binary heads (mesh/gltf.hpp): read_glb on the bytes; a head that reads is written again and must read back
// (what fayin writes it reads), with the same parts.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "mesh/gltf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto head = fayin::mesh::read_glb(bytes, "fuzz.glb");
  if (!head) return 0;
  const auto again = fayin::mesh::read_glb(fayin::mesh::write_glb(*head), "rewritten.glb");
  if (!again || again->parts.size() != head->parts.size()) {
    std::fprintf(stderr, "glb_fuzz: a head that read does not read back after write_glb: %s\n",
                 again ? "part count differs" : again.error().message.c_str());
    std::abort();
  }
  return 0;
}
