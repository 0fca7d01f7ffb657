#pragma once
// Small per-part geometry kernels: normals, orientation, volume, containment, nearest vertex.
#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.hpp"

namespace fayin::mesh {

// Area-weighted vertex normals (unit length; a vertex of no triangle gets +z).
Vertices vertex_normals(const Vertices& vertices_mm, const Triangles& triangles);
// Sets m.normals from its positions and triangles.
void update_normals(PartMesh& m);

// Signed volume (mm^3) enclosed by the triangles; positive when a closed mesh's triangles are
// counter-clockwise seen from outside. Meaningful for closed meshes only.
double signed_volume_mm3(const Vertices& vertices_mm, const Triangles& triangles);
// Reverses every triangle's winding.
void flip_triangles(Triangles& triangles);

// Generalised winding number of point p with respect to the triangles: ~1 inside a closed, outward
// oriented mesh, ~0 outside (Jacobson et al. 2013, solid angles of Van Oosterom & Strackee 1983).
double winding_number(const Vertices& vertices_mm, const Triangles& triangles, const Eigen::Vector3d& p);

// Index of the vertex nearest p (the first on ties); -1 when there are none.
int nearest_vertex(const Vertices& vertices_mm, const Eigen::Vector3d& p);

// Number of edges used by other than exactly two triangles (0 for a watertight manifold mesh).
int boundary_edge_count(const Triangles& triangles);

// Splits the triangles into edge-connected components (a part may be several closed shells, e.g. one
// per tooth): each component's triangles, in the original order.
std::vector<Triangles> components(const Triangles& triangles, Eigen::Index vertex_count);

// Appends src's vertices, normals and triangles (re-indexed) to dst.
void append(PartMesh& dst, const PartMesh& src);

// Applies x' = s R x + t to positions and R to normals.
void transform(PartMesh& m, double scale, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

}  // namespace fayin::mesh
