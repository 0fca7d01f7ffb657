#include "deform/palate_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace fayin::deform {
namespace {

constexpr double kRowInset_mm = 1.5;      // the front and back rows this far inside the palate's ends
constexpr double kColumnInset_mm = 1.5;   // the outer columns this far inside its edge
constexpr double kFrontRowSpread = 0.75;  // the front row's six across this share of the width
constexpr double kProfileStep_mm = 0.25;

constexpr double kTeethInset_mm = 1.0;  // and this far inside the upper teeth's lingual side
// The front row this far behind the central incisors' lingual face where that is nearer than the palate's front:
// on the lingual gum line, as far forward as the palate goes (an EPG plate's front row lies behind the incisors).
constexpr double kBehindIncisors_mm = 0.7;
constexpr double kNearRow_mm = 2.0;  // widths at a row: over the vertices within this of its x
// Teeth below this height (above the incisal edge) are the crowns' lower parts; the lingual side is taken over
// the upper part, where the crowns meet the gum and the palate.
constexpr double kLingualFromZ_mm = 5.0;
// The central incisors stand across the midline in front of the palate: teeth closer to the midline than
// this are not the dental arch's side.
constexpr double kArchSideFrom_mm = 3.0;

bool finite(double v) { return std::isfinite(v); }

// The smallest |y| of the upper teeth's upper parts near x, beyond the central incisors: where the arch's
// lingual side is at x (+infinity where no tooth is near).
double lingual_half_width(const mesh::PartMesh* teeth, double x) {
  double half = std::numeric_limits<double>::infinity();
  if (teeth == nullptr) return half;
  const auto& t = teeth->vertices_mm;
  for (Eigen::Index k = 0; k < t.rows(); ++k)
    if (std::abs(t(k, 0) - x) < kNearRow_mm && t(k, 2) > kLingualFromZ_mm && std::abs(t(k, 1)) > kArchSideFrom_mm)
      half = std::min(half, std::abs(t(k, 1)));
  return half;
}

// The roof's height above (x, y), or, where nothing is above (past the palate's edge), above the nearest
// point towards the midline that has a roof.
std::optional<Eigen::Vector3d> on_roof(const RoofField& roof, double x, double y) {
  for (double shrink = 0.0; shrink <= std::abs(y); shrink += kProfileStep_mm) {
    const double yy = y - std::copysign(shrink, y);
    const double z = roof.ceiling_at(x, yy);
    if (finite(z)) return Eigen::Vector3d(x, yy, z);
  }
  return std::nullopt;
}

// The lingual face of the central incisors' upper parts (the smallest x of the upper teeth within
// kArchSideFrom_mm of the midline, above kLingualFromZ_mm): the palate's front for the electrodes, which a gum
// over the incisors (part of the palate's mesh on the default head) reaches past. +infinity without teeth.
double incisors_lingual_x(const mesh::PartMesh* teeth) {
  double x = std::numeric_limits<double>::infinity();
  if (teeth == nullptr) return x;
  const auto& t = teeth->vertices_mm;
  for (Eigen::Index k = 0; k < t.rows(); ++k)
    if (std::abs(t(k, 1)) < kArchSideFrom_mm && t(k, 2) > kLingualFromZ_mm) x = std::min(x, t(k, 0));
  return x;
}

}  // namespace

int epg_row_size(int row) { return row == 0 ? 6 : 8; }

EpgLayout epg_layout(const mesh::Head& head, const RoofField& roof) {
  EpgLayout layout;
  const mesh::PartMesh* palate = head.find(mesh::Part::hard_palate);
  if (palate == nullptr || palate->vertices_mm.rows() == 0 || roof.empty()) return layout;
  const auto& v = palate->vertices_mm;
  const mesh::PartMesh* teeth = head.find(mesh::Part::upper_teeth);
  const double front = std::min(v.col(0).maxCoeff() - kRowInset_mm, incisors_lingual_x(teeth) - kBehindIncisors_mm);
  const double back = v.col(0).minCoeff() + kRowInset_mm;

  // The roof's midline from front to back, and its arc length.
  std::vector<Eigen::Vector2d> profile;  // (x, z)
  for (double x = front; x >= back; x -= kProfileStep_mm) {
    const double z = roof.ceiling_at(x, 0.0);
    if (finite(z)) profile.emplace_back(x, z);
  }
  if (profile.size() < 2) return layout;
  std::vector<double> arc(profile.size(), 0.0);
  for (std::size_t i = 1; i < profile.size(); ++i) arc[i] = arc[i - 1] + (profile[i] - profile[i - 1]).norm();

  for (int row = 0; row < kEpgRows; ++row) {
    const double s = arc.back() * row / (kEpgRows - 1);
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(arc.begin(), arc.end(), s) - arc.begin());
    const double x = profile[std::min(i, profile.size() - 1)].x();
    // The palate's half width at the row: its farthest vertex from the midline within 2 mm of x; and no
    // farther than the upper teeth's lingual side (so that no electrode lies on a tooth's crown).
    double half = 0.0;
    for (Eigen::Index k = 0; k < v.rows(); ++k)
      if (std::abs(v(k, 0) - x) < kNearRow_mm) half = std::max(half, std::abs(v(k, 1)));
    half = std::max(0.0, std::min(half - kColumnInset_mm, lingual_half_width(teeth, x) - kTeethInset_mm));
    if (row == 0) half *= kFrontRowSpread;
    const int n = epg_row_size(row);
    for (int column = 0; column < n; ++column) {
      const double y = -half + 2.0 * half * column / (n - 1);
      const std::optional<Eigen::Vector3d> p = on_roof(roof, x, y);
      if (!p) return EpgLayout{};
      layout.electrodes.push_back(Electrode{row, column, *p});
    }
  }
  return layout;
}

std::uint64_t palate_contacts(const EpgLayout& layout, const RoofField& roof, const Eigen::Ref<const Points>& tongue_mm) {
  if (layout.empty()) return 0;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const Electrode& e : layout.electrodes) {
    lo = lo.cwiseMin(e.position_mm.head<2>());
    hi = hi.cwiseMax(e.position_mm.head<2>());
  }
  lo.array() -= kElectrodeRadius_mm;
  hi.array() += kElectrodeRadius_mm;
  const double r2 = kElectrodeRadius_mm * kElectrodeRadius_mm;
  std::uint64_t on = 0;
  for (Eigen::Index k = 0; k < tongue_mm.rows(); ++k) {
    const Eigen::Vector3d p = tongue_mm.row(k).transpose();
    // Cheap rejections first: outside the electrodes' box, or farther below the roof than the contact distance
    // (the cell's floor is a lower bound of the ceiling: most of the tongue, most frames).
    if (p.x() < lo.x() || p.x() > hi.x() || p.y() < lo.y() || p.y() > hi.y()) continue;
    if (p.z() < roof.cell_floor_at(p.x(), p.y()) - kContactDistance_mm) continue;
    std::uint64_t near = 0;
    for (std::size_t i = 0; i < layout.electrodes.size(); ++i) {
      const Eigen::Vector3d& e = layout.electrodes[i].position_mm;
      if ((p.head<2>() - e.head<2>()).squaredNorm() <= r2) near |= std::uint64_t{1} << i;
    }
    if ((near & ~on) == 0) continue;
    // Touching: within the contact distance of the roof right above the vertex.
    const double ceiling = roof.ceiling_at(p.x(), p.y());
    if (finite(ceiling) && p.z() >= ceiling - kContactDistance_mm) on |= near;
  }
  return on;
}

}  // namespace fayin::deform
