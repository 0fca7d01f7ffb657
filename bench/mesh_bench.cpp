// Prints how long the procedural default head and its .glb take to build (one run each, after a warm-up).
#include <chrono>
#include <cstdio>

#include "mesh/default_head.hpp"
#include "mesh/gltf.hpp"
#include "store/default_speaker.hpp"

int main() {
  using clock = std::chrono::steady_clock;
  const auto speaker = fayin::store::default_speaker();
  if (!speaker) return 1;
  (void)fayin::mesh::default_head(speaker->rest_mm);
  const auto t0 = clock::now();
  const fayin::mesh::Head head = fayin::mesh::default_head(speaker->rest_mm);
  const auto t1 = clock::now();
  const std::string glb = fayin::mesh::write_glb(head);
  const auto t2 = clock::now();
  std::printf("default head: %zu vertices, generated in %.1f ms; glb %zu bytes in %.1f ms\n", head.vertex_count(),
              std::chrono::duration<double, std::milli>(t1 - t0).count(), glb.size(),
              std::chrono::duration<double, std::milli>(t2 - t1).count());
  return 0;
}
