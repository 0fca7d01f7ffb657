#pragma once
// Keeps the tongue below the roof of the mouth. The roof is the lower surface of the hard palate and the
// upper teeth seen from below: the ceiling at (x, y) is the lowest z at which any of their triangles crosses
// the vertical through it (exact, surface_field.hpp). A tongue vertex that a frame would lift above
// ceiling - kTongueClearance_mm at its current (x, y) is projected straight down onto that limit. A coarse
// grid of per-cell minima (conservative: never above the true surface) rejects most vertices cheaply.
// A tongue vertex that is already above the limit in the rest pose (a true overlap of the head's model) may
// stay at its rest height but no higher: its limit is max(rest z, ceiling - clearance) wherever it moves,
// so that a zero displacement still leaves every vertex where it was and no frame lifts it further in.
//
// A sibilant fricative's groove (tongue_sides.hpp, "The groove") deepens the clearance along the midline: by
// groove g in [0, 1], a vertex at |y| keeps kTongueClearance_mm + g · (kGrooveDepth_mm - kTongueClearance_mm) ·
// (1 - smoothstep(kGrooveFull_mm, kGrooveEdge_mm, |y|)) below the roof.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "deform/sibson_weights.hpp"
#include "deform/surface_field.hpp"
#include "mesh/mesh.hpp"

namespace fayin::deform {

inline constexpr double kRoofCell_mm = 1.0;
inline constexpr double kTongueClearance_mm = 0.3;
// The groove: deeper than EPG's contact distance (1 mm, palate_contact.hpp) over the middle, so that the middle
// electrodes stay off; as wide as their 2 mm contact radius needs to open the two middle columns of a row
// (3.3-3.9 mm apart on the default head) and not the next.
inline constexpr double kGrooveDepth_mm = 1.5;
inline constexpr double kGrooveFull_mm = 3.5, kGrooveEdge_mm = 5.0;

// The clearance below the roof of a tongue vertex at |y| = abs_y_mm under groove g in [0, 1].
double roof_clearance_mm(double groove, double abs_y_mm);
// The field's size is bounded: a head spans ~250 mm, so 1 mm cells need at most 256 x 256.
inline constexpr int kMaxRoofCells = 1024;

struct RoofField {
  Eigen::Vector2d origin_mm = Eigen::Vector2d::Zero();  // (x, y) of cell (0, 0)'s corner
  double cell_mm = kRoofCell_mm;
  int nx = 0, ny = 0;
  std::vector<double> ceiling_mm;  // nx * ny, row ix * ny + iy: a lower bound of the ceiling in the cell
  SurfaceField surface;            // the exact surfaces of palate and upper teeth

  bool empty() const { return ceiling_mm.empty(); }
  // The exact ceiling above (x, y): +infinity where no roof lies above.
  double ceiling_at(double x_mm, double y_mm) const;
  // A lower bound of ceiling_at over (x, y)'s grid cell (cheap): +infinity outside the field.
  double cell_floor_at(double x_mm, double y_mm) const;
};

// The roof of a head: its hard palate and upper teeth (empty when it has neither).
RoofField roof_field(const mesh::Head& head);

// Per tongue vertex, the height it may keep whatever the ceiling: its rest z when the rest position is
// already above the exact ceiling - clearance (a rest overlap), -infinity for every other vertex.
std::vector<double> roof_rest_limits(const RoofField& roof, const Eigen::Ref<const Points>& tongue_rest_mm);

// Projects every row of inout_mm that lies above max(rest limit, ceiling - clearance) at its current (x, y)
// down onto it; returns how many were moved.
std::size_t clamp_below_roof(const RoofField& roof, const std::vector<double>& rest_limit_mm, Eigen::Ref<Points> inout_mm);
// The same for the listed rows only (the ones a frame moved), under groove g in [0, 1].
std::size_t clamp_below_roof(const RoofField& roof, const std::vector<double>& rest_limit_mm, const std::vector<int>& rows,
                             Eigen::Ref<Points> inout_mm, double groove = 0.0);

}  // namespace fayin::deform
