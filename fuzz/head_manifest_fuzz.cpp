// Head manifests (mesh/manifest.hpp, docs/head.md) from text: parts from files in an asset folder (a small OBJ
// with two groups, written once into a temporary folder), landmarks, registration pairs; the default speaker's
// rest pose. Parts a manifest neither gives nor omits come from the procedural head, which is slow (~30 ms):
// the seeds give or omit all nine.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "mesh/manifest.hpp"
#include "store/default_speaker.hpp"

namespace {

// A tetrahedron per group, in mm-sized units.
constexpr std::string_view kObj =
    "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n"
    "v 20 0 0\nv 30 0 0\nv 20 10 0\nv 20 0 10\n"
    "g a\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"
    "g b\nf 5 7 6\nf 5 6 8\nf 6 7 8\nf 7 5 8\n";

struct Assets {
  std::filesystem::path dir;
  fayin::synth::Pose rest;
  Assets() {
    char pattern[] = "/tmp/fayin-head-manifest-fuzz-XXXXXX";
    if (!mkdtemp(pattern)) {
      std::perror("head_manifest_fuzz: mkdtemp");
      std::abort();
    }
    dir = pattern;
    std::ofstream(dir / "t.obj") << kObj;
    rest = fayin::store::default_speaker().value().rest_mm;
  }
  ~Assets() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Assets assets;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)fayin::mesh::load_head_manifest_text(text, "fuzz.json", assets.dir, assets.rest);
  return 0;
}
