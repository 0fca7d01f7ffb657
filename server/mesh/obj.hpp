#pragma once
// Wavefront OBJ, the subset heads come in: `v x y z`, `vn x y z`, `vt ...` (ignored), faces `f` with
// `i`, `i/t`, `i//n`, `i/t/n` corners (negative = relative) and polygons fan-triangulated, groups from
// `g` or `o`. Everything else (`s`, `usemtl`, `mtllib`, comments) is skipped.
#include <expected>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh.hpp"
#include "mesh/mesh_error.hpp"

namespace fayin::mesh {

struct ObjMesh {
  Vertices positions;               // #V by 3, in the file's units
  Vertices normals;                 // #V by 3 averaged from the vn the faces name, or 0 rows without vn
  Triangles triangles;              // #F by 3, 0-based
  std::vector<int> triangle_group;  // #F: index into groups
  std::vector<std::string> groups;  // "" for faces before any g/o line
};

// Errors name source and the 1-based line: "mesh: tongue.obj:12: face index 40 out of range (30 vertices)".
std::expected<ObjMesh, MeshError> read_obj(std::istream& in, std::string_view source);
std::expected<ObjMesh, MeshError> read_obj_file(const std::filesystem::path& path);

// The triangles of one group as a part, with only the vertices they use (renumbered in order of first
// use); with an empty group, all triangles and all vertices in the file's numbering.
// Normals come from the file when it has them, else from the triangles.
std::expected<PartMesh, MeshError> obj_part(const ObjMesh& obj, Part part, std::string_view group, std::string_view source);

// Writes the part as OBJ (v, vn, f i//i), e.g. to inspect a head in a viewer.
void write_obj(std::ostream& out, const PartMesh& m);

}  // namespace fayin::mesh
