#pragma once
// Sibson natural-neighbour coordinates of points with respect to a set of control points (Sibson 1980;
// used for Dirichlet free-form deformation by Moccozet & Magnenat-Thalmann 1997). This header exposes only
// Eigen types: CGAL is included by sibson_weights.cpp alone, because it is slow to compile.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstddef>
#include <expected>
#include <functional>
#include <string>
#include <vector>

namespace fayin::deform {

// #rows by #controls, one row per point; row-major so that a frame walks it row by row.
using Weights = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
// #N by 3 positions in mm.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// How one point's coordinates were obtained. CGAL fails for points outside the control hull and may fail
// (or throw) for points whose conflict region reaches the hull; such points fall back, in order, to the
// barycentric coordinates of the Delaunay tetrahedron that contains them, and outside the hull to the nearest
// control point. Every fallback still sums to one and is non-negative, so a frame is never NaN and
// translating all controls still translates the point.
enum class CoordinateSource { sibson, barycentric, nearest };

struct SibsonWeights {
  Weights weights;                       // #points by #controls, every row sums to 1, entries >= 0
  std::vector<CoordinateSource> source;  // per point
  std::size_t sibson_count = 0;
  std::size_t barycentric_count = 0;
  std::size_t nearest_count = 0;
};

struct WeightsError {
  std::string message;  // "deform: control points are coplanar"
};

// Called now and then with (points done, points in total).
using Progress = std::function<void(std::size_t done, std::size_t total)>;

// Entries below this (relative to the row's sum) are dropped before renormalizing: they are round-off of
// the volume sums and would only cost memory traffic in every frame.
inline constexpr double kMinWeight = 1e-12;

// The Sibson coordinates of every row of points_mm with respect to controls_mm (#C by 3, C >= 4, not all
// coplanar, pairwise distinct). A point that coincides with a control gets exactly 1 for it.
std::expected<SibsonWeights, WeightsError> sibson_weights(const Points& controls_mm, const Points& points_mm,
                                                          const Progress& progress = {});

}  // namespace fayin::deform
