#pragma once
// A head from files: a JSON manifest names each part's OBJ (or .glb) file, the landmark vertex of each
// sensor and landmark pairs for the registration into the head frame (Eigen::umeyama, similarity with
// scaling, so a head in decimetres with y up lands in mm with z up). Parts the manifest neither gives nor
// omits come from the procedural head. Format: docs/head.md.
#include <array>
#include <expected>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh.hpp"
#include "mesh/mesh_error.hpp"
#include "synth/sensors.hpp"

namespace fayin::mesh {

struct LoadedHead {
  Head head;
  double registration_scale = 1.0;   // mm per file unit
  double registration_rms_mm = 0.0;  // RMS of the registered pairs' residuals
  double registration_max_mm = 0.0;  // largest pair residual
  int registration_pairs = 0;
  // Per sensor: distance from its registered landmark vertex to its rest position, before pinning; -1 if none.
  std::array<double, synth::kSensorCount> landmark_error_mm{};
  std::vector<Part> procedural_parts;  // filled in from the procedural head
};

// Part files are resolved against asset_dir. rest_mm: the speaker's rest pose (registration targets of
// the sensor pairs, pin positions, and the procedural parts).
std::expected<LoadedHead, MeshError> load_head_manifest(const std::filesystem::path& manifest, const std::filesystem::path& asset_dir,
                                                        const synth::Pose& rest_mm);
// The same from the manifest's text (e.g. one compiled into the binary); source names it in errors.
std::expected<LoadedHead, MeshError> load_head_manifest_text(std::string_view text, std::string_view source,
                                                             const std::filesystem::path& asset_dir, const synth::Pose& rest_mm);

}  // namespace fayin::mesh
