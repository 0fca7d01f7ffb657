#include "deform/roof.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fayin::deform {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

double roof_clearance_mm(double groove, double abs_y_mm) {
  if (groove <= 0.0 || abs_y_mm >= kGrooveEdge_mm) return kTongueClearance_mm;
  const double t = std::clamp((abs_y_mm - kGrooveFull_mm) / (kGrooveEdge_mm - kGrooveFull_mm), 0.0, 1.0);
  return kTongueClearance_mm + std::min(groove, 1.0) * (kGrooveDepth_mm - kTongueClearance_mm) * (1.0 - t * t * (3.0 - 2.0 * t));
}

double RoofField::ceiling_at(double x_mm, double y_mm) const { return surface.span_at(x_mm, y_mm).lowest_mm; }

double RoofField::cell_floor_at(double x_mm, double y_mm) const {
  if (empty()) return kInfinity;
  const double fx = std::floor((x_mm - origin_mm.x()) / cell_mm);
  const double fy = std::floor((y_mm - origin_mm.y()) / cell_mm);
  if (!(fx >= 0 && fx < nx && fy >= 0 && fy < ny)) return kInfinity;
  return ceiling_mm[static_cast<std::size_t>(fx) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(fy)];
}

RoofField roof_field(const mesh::Head& head) {
  std::vector<const mesh::PartMesh*> parts;
  for (mesh::Part p : {mesh::Part::hard_palate, mesh::Part::upper_teeth})
    if (const mesh::PartMesh* m = head.find(p); m != nullptr && m->vertices_mm.rows() > 0 && m->triangles.rows() > 0) parts.push_back(m);
  RoofField field;
  if (parts.empty()) return field;
  field.surface = SurfaceField(parts);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInfinity), hi = Eigen::Vector2d::Constant(-kInfinity);
  for (const mesh::PartMesh* m : parts) {
    lo = lo.cwiseMin(m->vertices_mm.leftCols<2>().colwise().minCoeff().transpose());
    hi = hi.cwiseMax(m->vertices_mm.leftCols<2>().colwise().maxCoeff().transpose());
  }
  field.cell_mm = kRoofCell_mm;
  field.origin_mm = lo - Eigen::Vector2d::Constant(field.cell_mm);
  const Eigen::Vector2d cells = ((hi - field.origin_mm) / field.cell_mm).array().ceil() + 1;
  field.nx = static_cast<int>(std::min<double>(cells.x(), kMaxRoofCells));
  field.ny = static_cast<int>(std::min<double>(cells.y(), kMaxRoofCells));
  field.ceiling_mm.assign(static_cast<std::size_t>(field.nx) * static_cast<std::size_t>(field.ny), kInfinity);
  auto cell_of = [&](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / field.cell_mm)), 0, n - 1);
  };
  for (const mesh::PartMesh* m : parts) {
    for (Eigen::Index t = 0; t < m->triangles.rows(); ++t) {
      Eigen::Matrix3d tri;  // rows are the corners
      for (int k = 0; k < 3; ++k) tri.row(k) = m->vertices_mm.row(m->triangles(t, k));
      const double z = tri.col(2).minCoeff();
      const int x0 = cell_of(tri.col(0).minCoeff(), field.origin_mm.x(), field.nx);
      const int x1 = cell_of(tri.col(0).maxCoeff(), field.origin_mm.x(), field.nx);
      const int y0 = cell_of(tri.col(1).minCoeff(), field.origin_mm.y(), field.ny);
      const int y1 = cell_of(tri.col(1).maxCoeff(), field.origin_mm.y(), field.ny);
      for (int ix = x0; ix <= x1; ++ix)
        for (int iy = y0; iy <= y1; ++iy) {
          double& c = field.ceiling_mm[static_cast<std::size_t>(ix) * static_cast<std::size_t>(field.ny) + static_cast<std::size_t>(iy)];
          c = std::min(c, z);
        }
    }
  }
  return field;
}

std::vector<double> roof_rest_limits(const RoofField& roof, const Eigen::Ref<const Points>& tongue_rest_mm) {
  std::vector<double> limits(static_cast<std::size_t>(tongue_rest_mm.rows()), -kInfinity);
  for (Eigen::Index i = 0; i < tongue_rest_mm.rows(); ++i) {
    const double limit = roof.ceiling_at(tongue_rest_mm(i, 0), tongue_rest_mm(i, 1)) - kTongueClearance_mm;
    if (tongue_rest_mm(i, 2) > limit) limits[static_cast<std::size_t>(i)] = tongue_rest_mm(i, 2);
  }
  return limits;
}

namespace {

bool clamp_row(const RoofField& roof, const std::vector<double>& rest_limit_mm, Eigen::Index i, Eigen::Ref<Points>& inout_mm,
               double groove) {
  const double x = inout_mm(i, 0), y = inout_mm(i, 1), z = inout_mm(i, 2);
  const double rest_limit = rest_limit_mm[static_cast<std::size_t>(i)];
  const double clearance = roof_clearance_mm(groove, std::abs(y));
  // The grid's lower bound decides most vertices without touching a triangle.
  if (!(z > roof.cell_floor_at(x, y) - clearance) || !(z > rest_limit)) return false;
  const double limit = std::max(rest_limit, roof.ceiling_at(x, y) - clearance);
  if (!(z > limit)) return false;
  inout_mm(i, 2) = limit;
  return true;
}

}  // namespace

std::size_t clamp_below_roof(const RoofField& roof, const std::vector<double>& rest_limit_mm, Eigen::Ref<Points> inout_mm) {
  if (roof.empty()) return 0;
  std::size_t moved = 0;
  for (Eigen::Index i = 0; i < inout_mm.rows(); ++i) moved += clamp_row(roof, rest_limit_mm, i, inout_mm, 0.0) ? 1 : 0;
  return moved;
}

std::size_t clamp_below_roof(const RoofField& roof, const std::vector<double>& rest_limit_mm, const std::vector<int>& rows,
                             Eigen::Ref<Points> inout_mm, double groove) {
  if (roof.empty()) return 0;
  std::size_t moved = 0;
  for (int i : rows) moved += clamp_row(roof, rest_limit_mm, i, inout_mm, groove) ? 1 : 0;
  return moved;
}

}  // namespace fayin::deform
