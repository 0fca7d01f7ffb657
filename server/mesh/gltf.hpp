#pragma once
// glTF 2.0 binary (.glb) for a head's rest pose: one mesh per part (POSITION and NORMAL float32 with
// min/max, uint32 indices), one material per part (baseColorFactor; the face alphaMode BLEND), one node
// per part named as the part, all children of a root node "head" that scales mm to metres and turns the
// EMA frame (x anterior, y left, z up) into glTF's (y up, +z towards the viewer). Accessors stay in mm in
// the head frame, as streaming quantizes them. The scene's extras carry the head name, the landmarks
// ({sensor, part, vertex}), the jaw hinge and axis.
#include <expected>
#include <string>
#include <string_view>

#include "mesh/mesh.hpp"
#include "mesh/mesh_error.hpp"

namespace fayin::mesh {

inline constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
inline constexpr std::uint32_t kGlbVersion = 2;
inline constexpr std::uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
inline constexpr std::uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"

// The .glb bytes. Deterministic: the same head gives the same bytes.
std::string write_glb(const Head& head);

// Reads what write_glb writes (and glTF files of the same subset: triangle primitives with float32
// POSITION, optional NORMAL, uint8/16/32 indices, nodes named as parts). Errors name source.
std::expected<Head, MeshError> read_glb(std::string_view bytes, std::string_view source);

}  // namespace fayin::mesh
