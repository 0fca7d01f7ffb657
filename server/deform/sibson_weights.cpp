// Sibson natural-neighbour coordinates with CGAL's 3D Delaunay triangulation (CGAL Interpolation package,
// sibson_natural_neighbor_coordinates_3). The only file of fayin that includes CGAL.
#include "deform/sibson_weights.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/natural_neighbor_coordinates_3.h>

#include <Eigen/Dense>
#include <cmath>
#include <exception>
#include <limits>
#include <utility>

namespace fayin::deform {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;           // Epick
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel>;  // info = control index
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using Point3 = Kernel::Point_3;

// How often progress is reported, in points.
constexpr std::size_t kProgressEvery = 2048;
// A Sibson coordinate more negative than this (relative) is not round-off: the computation failed.
constexpr double kNegativeTolerance = 1e-9;

using Row = std::vector<std::pair<int, double>>;

// Drops tiny and negative round-off, then divides by the sum. False when nothing is left.
bool normalize(Row& row) {
  double sum = 0;
  for (const auto& [c, w] : row) sum += w;
  if (!(sum > 0) || !std::isfinite(sum)) return false;
  Row kept;
  double kept_sum = 0;
  for (const auto& [c, w] : row) {
    if (!std::isfinite(w) || w < -kNegativeTolerance * sum) return false;
    if (w <= kMinWeight * sum) continue;
    kept.emplace_back(c, w);
    kept_sum += w;
  }
  if (kept.empty()) return false;
  for (auto& [c, w] : kept) w /= kept_sum;
  row = std::move(kept);
  return true;
}

// CGAL's Sibson coordinates of q, or false when CGAL reports (or throws) a failure.
bool sibson_row(const Delaunay& dt, const Point3& q, Delaunay::Cell_handle hint, Row& row) {
  std::vector<std::pair<Delaunay::Vertex_handle, double>> coords;
  double norm = 0;
  try {
    auto result = CGAL::sibson_natural_neighbor_coordinates_3(dt, q, std::back_inserter(coords), norm, hint);
    if (!result.third) return false;
  } catch (const std::exception&) {
    // CGAL 5.5 asserts (throws CGAL::Assertion_exception) for some points near the hull (DESIGN §6).
    return false;
  }
  row.clear();
  for (const auto& [v, a] : coords) row.emplace_back(v->info(), a);
  return normalize(row);
}

// Barycentric coordinates of q in the finite tetrahedron c.
bool barycentric_row(const Delaunay::Cell_handle c, const Eigen::Vector3d& q, Row& row) {
  Eigen::Vector3d p[4];
  for (int i = 0; i < 4; ++i) {
    const Point3& v = c->vertex(i)->point();
    p[i] = {v.x(), v.y(), v.z()};
  }
  Eigen::Matrix3d m;
  m << p[1] - p[0], p[2] - p[0], p[3] - p[0];
  const double det = m.determinant();
  if (!(std::abs(det) > 1e-12)) return false;
  const Eigen::Vector3d l = m.inverse() * (q - p[0]);
  row = {
      {c->vertex(0)->info(), 1.0 - l.sum()}, {c->vertex(1)->info(), l.x()}, {c->vertex(2)->info(), l.y()}, {c->vertex(3)->info(), l.z()}};
  for (auto& [i, w] : row) w = std::max(w, 0.0);  // q is inside c up to round-off
  return normalize(row);
}

int nearest_control(const Points& controls_mm, const Eigen::Vector3d& q) {
  Eigen::Index best = 0;
  (controls_mm.rowwise() - q.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

}  // namespace

std::expected<SibsonWeights, WeightsError> sibson_weights(const Points& controls_mm, const Points& points_mm, const Progress& progress) {
  const auto n_controls = static_cast<int>(controls_mm.rows());
  if (n_controls < 4) return std::unexpected(WeightsError{"deform: fewer than 4 control points"});
  if (!controls_mm.allFinite() || !points_mm.allFinite())
    return std::unexpected(WeightsError{"deform: a control point or vertex is not finite"});

  std::vector<std::pair<Point3, int>> input;
  input.reserve(static_cast<std::size_t>(n_controls));
  for (int i = 0; i < n_controls; ++i) input.emplace_back(Point3(controls_mm(i, 0), controls_mm(i, 1), controls_mm(i, 2)), i);
  Delaunay dt(input.begin(), input.end());
  if (dt.dimension() != 3) return std::unexpected(WeightsError{"deform: control points are coplanar"});
  if (dt.number_of_vertices() != static_cast<std::size_t>(n_controls))
    return std::unexpected(WeightsError{"deform: two control points coincide"});

  SibsonWeights out;
  const auto n = static_cast<std::size_t>(points_mm.rows());
  out.source.resize(n);
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(n * 8);
  Delaunay::Cell_handle hint;
  Row row;
  for (std::size_t r = 0; r < n; ++r) {
    const auto ri = static_cast<Eigen::Index>(r);
    const Eigen::Vector3d q = points_mm.row(ri).transpose();
    const Point3 qp(q.x(), q.y(), q.z());
    // Neighbouring vertices lie in neighbouring cells: start each search from the previous point's cell.
    Delaunay::Locate_type lt;
    int li = 0, lj = 0;
    const Delaunay::Cell_handle c = dt.locate(qp, lt, li, lj, hint);
    hint = c;
    CoordinateSource source = CoordinateSource::sibson;
    if (!sibson_row(dt, qp, c, row)) {
      if (!dt.is_infinite(c) && barycentric_row(c, q, row)) {
        source = CoordinateSource::barycentric;
      } else {
        row = {{nearest_control(controls_mm, q), 1.0}};
        source = CoordinateSource::nearest;
      }
    }
    out.source[r] = source;
    switch (source) {
      case CoordinateSource::sibson: ++out.sibson_count; break;
      case CoordinateSource::barycentric: ++out.barycentric_count; break;
      case CoordinateSource::nearest: ++out.nearest_count; break;
    }
    for (const auto& [col, w] : row) triplets.emplace_back(static_cast<int>(r), col, w);
    if (progress && ((r + 1) % kProgressEvery == 0 || r + 1 == n)) progress(r + 1, n);
  }
  out.weights.resize(static_cast<int>(n), n_controls);
  out.weights.setFromTriplets(triplets.begin(), triplets.end());
  out.weights.makeCompressed();
  return out;
}

}  // namespace fayin::deform
