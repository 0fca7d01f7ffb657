#pragma once
// The geometry of a cut through a part, for the midsagittal cutaway (docs/render.md): where the plane y = c
// meets a part's triangles (the contour the cutaway outlines), and the holes of an open mesh (the face is open at
// the mouth), which the cutaway closes with a fan of triangles so that its stencil parity test sees a closed
// surface. Plain C++ on the posed positions: no GL.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "mesh/mesh.hpp"

namespace fayin::render {

// A piece of the contour in the cut plane: its ends as (x, z) in mm.
struct CutSegment {
  Eigen::Vector2f a_mm;
  Eigen::Vector2f b_mm;
};

// Where the plane y = plane_y_mm cuts the triangles: one segment for each triangle with vertices on both sides
// of it (a vertex on the plane counts as below it, so a ring of vertices lying in the plane gives its own edges
// once, not twice). positions_mm is #V x 3 floats, triangles index it. In triangle order; not chained.
std::vector<CutSegment> cut_segments(std::span<const float> positions_mm, const mesh::Triangles& triangles, float plane_y_mm);

// The boundary of the triangles as closed loops of vertex indices, each in the order its edges run: the directed
// edges whose reverse no triangle has. Empty for a closed (watertight, consistently oriented) mesh. A boundary
// that does not close into a loop (a non-manifold mesh) is left out.
std::vector<std::vector<int>> boundary_loops(const mesh::Triangles& triangles);

// The triangles that close each loop with a fan around a new vertex, the loop's centroid, which the caller
// appends after the mesh's vertex_count vertices in loop order (loop k's centroid is vertex vertex_count + k).
mesh::Triangles hole_fans(const std::vector<std::vector<int>>& loops, int vertex_count);

// The centroid of each loop (#loops x 3 floats), to append to positions_mm for hole_fans.
std::vector<float> loop_centroids(std::span<const float> positions_mm, const std::vector<std::vector<int>>& loops);

}  // namespace fayin::render
