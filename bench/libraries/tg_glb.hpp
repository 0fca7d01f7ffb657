#pragma once
// The .glb reader and writer of server/mesh/gltf.cpp rewritten on Debian's tinygltf 2.7 (libtinygltf-dev):
// what a replacement would be, with the same public behaviour (write_glb's document, read_glb's checks made on
// tinygltf's Model instead of on the JSON). Only for the comparison in docs/head.md, "Kept libraries" (built by hand
// as docs/libraries.md says; not part of the CMake build).
#include <expected>
#include <string>
#include <string_view>

#include "mesh/mesh.hpp"
#include "mesh/mesh_error.hpp"

namespace tg {

std::string write_glb(const fayin::mesh::Head& head);
std::expected<fayin::mesh::Head, fayin::mesh::MeshError> read_glb(std::string_view bytes, std::string_view source);

}  // namespace tg
