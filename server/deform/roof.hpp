#pragma once
// Keeps the tongue below the roof of the mouth. The roof is the lower surface of the hard palate and the
// upper teeth seen from below: a height field over (x, y) whose value in a cell is the lowest z of any of
// their triangles that overlap the cell (conservative: never above the true surface). A tongue vertex
// that a frame would lift above ceiling - kTongueClearance_mm is projected straight down onto it.
// A tongue vertex that is already above that limit in the rest pose (the head's modelling overlaps) keeps
// its rest overlap as an allowance, so that a zero displacement still leaves every vertex where it was.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "deform/sibson_weights.hpp"
#include "mesh/mesh.hpp"

namespace fayin::deform {

inline constexpr double kRoofCell_mm = 1.0;
inline constexpr double kTongueClearance_mm = 0.3;
// The field's size is bounded: a head spans ~250 mm, so 1 mm cells need at most 256 x 256.
inline constexpr int kMaxRoofCells = 1024;

struct RoofField {
  Eigen::Vector2d origin_mm = Eigen::Vector2d::Zero();  // (x, y) of cell (0, 0)'s corner
  double cell_mm = kRoofCell_mm;
  int nx = 0, ny = 0;
  std::vector<double> ceiling_mm;  // nx * ny, row ix * ny + iy; +infinity where no roof lies above

  bool empty() const { return ceiling_mm.empty(); }
  // The ceiling above (x, y), +infinity outside the field.
  double ceiling_at(double x_mm, double y_mm) const;
};

// The roof of a head: its hard palate and upper teeth (empty when it has neither).
RoofField roof_field(const mesh::Head& head);

// Per tongue vertex, how far its rest position already reaches above ceiling - clearance (0 for most).
std::vector<double> roof_allowance(const RoofField& roof, const Eigen::Ref<const Points>& tongue_rest_mm);

// Projects every row of inout_mm that lies above its limit down onto it; returns how many were moved.
std::size_t clamp_below_roof(const RoofField& roof, const std::vector<double>& allowance_mm, Eigen::Ref<Points> inout_mm);
// The same for the listed rows only (the ones a frame moved).
std::size_t clamp_below_roof(const RoofField& roof, const std::vector<double>& allowance_mm, const std::vector<int>& rows,
                             Eigen::Ref<Points> inout_mm);

}  // namespace fayin::deform
