#pragma once
// glTF 2.0 binary (.glb) for a head's rest pose: one mesh per part (POSITION and NORMAL float32 with
// min/max, uint32 indices), one material per part (baseColorFactor; the face alphaMode BLEND), one node
// per part named as the part, all children of a root node "head" that scales mm to metres and turns the
// EMA frame (x anterior, y left, z up) into glTF's (y up, +z towards the viewer). Accessors stay in mm in
// the head frame, as streaming quantizes them. The scene's extras carry the head name, the landmarks
// ({sensor, part, vertex}), the jaw hinge and axis.
#include <cstddef>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh.hpp"
#include "mesh/mesh_error.hpp"

namespace fayin::mesh {

inline constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
inline constexpr std::uint32_t kGlbVersion = 2;
inline constexpr std::uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
inline constexpr std::uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"
// A glb larger than this is not a head; refusing it bounds what a hostile file can make us allocate.
inline constexpr std::size_t kMaxGlbBytes = std::size_t{1} << 30;

// The .glb bytes. Deterministic: the same head gives the same bytes.
std::string write_glb(const Head& head);

// A clip of deformed positions to play in a glTF viewer. positions[f][i] is frame f's #V by 3 vertices (mm,
// head frame) of rest.parts[i], with the rows of that rest part; an empty matrix means the part does not move
// in this clip. Every frame names the same parts (positions[f].size() == rest.parts.size()).
struct ClipFrames {
  double fps = 0.0;
  std::vector<std::vector<Vertices>> positions;  // [frame][part index in rest.parts]
};

// A clip longer than this is refused: the shared one-hot weights accessor grows as frames^2.
inline constexpr std::size_t kMaxAnimatedFrames = 4096;

// The .glb of write_glb plus, for each part that moves, one morph target per frame (POSITION deltas from
// the rest pose, float32 with min/max; normals are not morphed) and one animation "clip" whose weights
// channels (STEP sampler, key i at time i / fps s, one-hot on target i) show frame i from i / fps on.
// Static parts are as in write_glb. Size: frames x (moving vertices x 12 + frames x 4 + 4) bytes plus the
// rest head (12 bytes per float per frame; the weights are shared by all moving parts). Errors: fps not
// finite and > 0, no frames, more than kMaxAnimatedFrames, frames naming different parts or rows than the
// rest, non-finite positions, or a result over 1 GiB.
std::expected<std::string, MeshError> write_animated_glb(const Head& rest, const ClipFrames& clip);

// Reads what write_glb writes (and glTF files of the same subset: triangle primitives with float32
// POSITION, optional NORMAL, uint8/16/32 indices, nodes named as parts). Errors name source.
std::expected<Head, MeshError> read_glb(std::string_view bytes, std::string_view source);

}  // namespace fayin::mesh
