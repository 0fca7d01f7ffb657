#include "mesh/mesh.hpp"

#include <array>

namespace fayin::mesh {
namespace {

// Colours the browser and the .glb use; the face is see-through so the tongue shows from the side.
constexpr std::array<PartInfo, kPartCount> kPartInfos = {{
    {"face", {0.93f, 0.76f, 0.66f, 0.30f}},
    {"upper_lip", {0.80f, 0.36f, 0.38f, 1.0f}},
    {"lower_lip", {0.78f, 0.34f, 0.36f, 1.0f}},
    {"upper_teeth", {0.96f, 0.95f, 0.90f, 1.0f}},
    {"lower_teeth", {0.94f, 0.93f, 0.88f, 1.0f}},
    {"jaw", {0.85f, 0.80f, 0.70f, 1.0f}},
    {"tongue", {0.86f, 0.42f, 0.45f, 1.0f}},
    {"hard_palate", {0.90f, 0.60f, 0.60f, 1.0f}},
    {"velum", {0.84f, 0.50f, 0.52f, 1.0f}},
    {"lower_gum", {0.90f, 0.60f, 0.60f, 1.0f}},  // the upper gum's, the hard palate's
}};

}  // namespace

std::span<const PartInfo> part_infos() { return kPartInfos; }

std::optional<Part> find_part(std::string_view name) {
  for (int i = 0; i < kPartCount; ++i)
    if (kPartInfos[static_cast<std::size_t>(i)].name == name) return static_cast<Part>(i);
  return std::nullopt;
}

const PartMesh* Head::find(Part p) const {
  for (const PartMesh& m : parts)
    if (m.part == p) return &m;
  return nullptr;
}

std::size_t Head::vertex_count() const {
  std::size_t n = 0;
  for (const PartMesh& m : parts) n += static_cast<std::size_t>(m.vertices_mm.rows());
  return n;
}

}  // namespace fayin::mesh
