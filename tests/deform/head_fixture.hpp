#pragma once
// The two heads the deformation tests run on, each bound once per test program: the procedural default head
// (server/mesh) and the test's own ellipsoid head; both glued to the default speaker's rest positions.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "deform/head_binding.hpp"
#include "deform/test_heads.hpp"
#include "mesh/default_head.hpp"
#include "store/default_speaker.hpp"

namespace fayin::deform::testing {

struct BoundHead {
  std::string name;
  mesh::Head head;
  HeadBinding binding;
};

inline synth::Speaker test_speaker() {
  auto s = store::default_speaker();
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? *s : synth::Speaker{};
}

inline const std::vector<BoundHead>& bound_heads() {
  static const std::vector<BoundHead> heads = [] {
    std::vector<BoundHead> out;
    const synth::Speaker speaker = test_speaker();
    for (auto& [name, head] : {std::pair{std::string("default"), mesh::default_head(speaker.rest_mm)},
                               std::pair{std::string("ellipsoids"), ellipsoid_head(speaker.rest_mm)}}) {
      auto binding = bind_head(head);
      EXPECT_TRUE(binding) << name << ": " << (binding ? "" : binding.error().message);
      if (binding) out.push_back({name, head, std::move(*binding)});
    }
    return out;
  }();
  return heads;
}

inline const mesh::PartMesh& part_of(const mesh::Head& head, mesh::Part p) {
  const mesh::PartMesh* m = head.find(p);
  EXPECT_NE(m, nullptr);
  return *m;
}

}  // namespace fayin::deform::testing
