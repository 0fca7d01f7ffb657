#include "render/cut_contour.hpp"

#include <array>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

namespace fayin::render {
namespace {

Eigen::Vector3f at(std::span<const float> p, int v) {
  const std::size_t i = 3 * static_cast<std::size_t>(v);
  return {p[i], p[i + 1], p[i + 2]};
}

std::uint64_t edge_key(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
}

}  // namespace

std::vector<CutSegment> cut_segments(std::span<const float> positions_mm, const mesh::Triangles& triangles, float plane_y_mm) {
  std::vector<CutSegment> out;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const std::array<Eigen::Vector3f, 3> v = {at(positions_mm, triangles(t, 0)), at(positions_mm, triangles(t, 1)),
                                              at(positions_mm, triangles(t, 2))};
    const std::array<bool, 3> above = {v[0].y() > plane_y_mm, v[1].y() > plane_y_mm, v[2].y() > plane_y_mm};
    if (above[0] == above[1] && above[1] == above[2]) continue;
    // Exactly two of the three edges cross the plane.
    Eigen::Vector2f ends[2];
    int found = 0;
    for (int e = 0; e < 3; ++e) {
      const int i = e, j = (e + 1) % 3;
      if (above[static_cast<std::size_t>(i)] == above[static_cast<std::size_t>(j)]) continue;
      const Eigen::Vector3f& p = v[static_cast<std::size_t>(i)];
      const Eigen::Vector3f& q = v[static_cast<std::size_t>(j)];
      const float s = (plane_y_mm - p.y()) / (q.y() - p.y());  // q.y() != p.y(): one is above, one is not
      const Eigen::Vector3f x = p + s * (q - p);
      ends[found++] = {x.x(), x.z()};
    }
    out.push_back({ends[0], ends[1]});
  }
  return out;
}

std::vector<std::vector<int>> boundary_loops(const mesh::Triangles& triangles) {
  std::unordered_set<std::uint64_t> edges;
  edges.reserve(static_cast<std::size_t>(triangles.rows()) * 3);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) edges.insert(edge_key(triangles(t, k), triangles(t, (k + 1) % 3)));
  // Boundary edges run one way only; each boundary vertex of a manifold mesh starts exactly one of them.
  std::unordered_map<int, int> next;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(t, k), b = triangles(t, (k + 1) % 3);
      if (!edges.contains(edge_key(b, a))) next.emplace(a, b);
    }
  std::vector<std::vector<int>> loops;
  std::unordered_set<int> used;
  // In the order the boundary's first vertices appear in the triangles, so that the result is deterministic.
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int start = triangles(t, k);
      if (!next.contains(start) || used.contains(start)) continue;
      std::vector<int> loop;
      int v = start;
      bool closed = false;
      while (!used.contains(v)) {
        used.insert(v);
        loop.push_back(v);
        const auto it = next.find(v);
        if (it == next.end()) break;
        v = it->second;
        if (v == start) {
          closed = true;
          break;
        }
      }
      if (closed && loop.size() >= 3) loops.push_back(std::move(loop));
    }
  return loops;
}

mesh::Triangles hole_fans(const std::vector<std::vector<int>>& loops, int vertex_count) {
  Eigen::Index rows = 0;
  for (const auto& loop : loops) rows += static_cast<Eigen::Index>(loop.size());
  mesh::Triangles fans(rows, 3);
  Eigen::Index r = 0;
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const int centre = vertex_count + static_cast<int>(k);
    const std::vector<int>& loop = loops[k];
    // Against the loop's direction: the boundary edge a -> b of the mesh becomes b -> a in the fan, as in a
    // consistently oriented closed surface (the stencil pass counts crossings and ignores winding anyway).
    for (std::size_t i = 0; i < loop.size(); ++i) fans.row(r++) << centre, loop[(i + 1) % loop.size()], loop[i];
  }
  return fans;
}

std::vector<float> loop_centroids(std::span<const float> positions_mm, const std::vector<std::vector<int>>& loops) {
  std::vector<float> out;
  out.reserve(loops.size() * 3);
  for (const std::vector<int>& loop : loops) {
    Eigen::Vector3f c = Eigen::Vector3f::Zero();
    for (int v : loop) c += at(positions_mm, v);
    c /= static_cast<float>(loop.size());
    out.insert(out.end(), {c.x(), c.y(), c.z()});
  }
  return out;
}

}  // namespace fayin::render
