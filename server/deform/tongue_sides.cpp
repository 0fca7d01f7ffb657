#include "deform/tongue_sides.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "deform/phoneme_rule.hpp"
#include "mesh/geometry.hpp"
#include "text/phoneme.hpp"

namespace fayin::deform {
namespace {

constexpr double kCell_mm = 1.0;
constexpr double kNear_mm = 2.0;  // the half width and the palate's edge at x: over vertices within this in x
constexpr double kInf = std::numeric_limits<double>::infinity();

// 0 at a, 1 at b (a > b runs the other way, as the front ramp does, backwards in x). Where the two coincide (two
// EPG rows at one x on a steep ridge) a step, 1 at and behind them: the front ramp's sense.
double smoothstep(double a, double b, double x) {
  if (a == b) return x <= a ? 1.0 : 0.0;
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Per 1 mm column of the tongue from x0, over its vertices within kNear_mm of the column: the largest |y| (its
// half width) and the lowest and highest z.
struct Columns {
  std::vector<double> half_width, bottom, top;
};

Columns tongue_columns(const Points& v, double x0, int n) {
  const auto size = static_cast<std::size_t>(n);
  Columns c{std::vector<double>(size, 0.0), std::vector<double>(size, kInf), std::vector<double>(size, -kInf)};
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const int lo = static_cast<int>(std::ceil((v(i, 0) - kNear_mm - x0) / kCell_mm));
    const int hi = static_cast<int>(std::floor((v(i, 0) + kNear_mm - x0) / kCell_mm));
    for (int k = std::max(0, lo); k <= std::min(n - 1, hi); ++k) {
      const auto u = static_cast<std::size_t>(k);
      c.half_width[u] = std::max(c.half_width[u], std::abs(v(i, 1)));
      c.bottom[u] = std::min(c.bottom[u], v(i, 2));
      c.top[u] = std::max(c.top[u], v(i, 2));
    }
  }
  return c;
}

// passes rounds of averaging each value with its mesh neighbours' (a vertex's value counts once per triangle
// it shares with a neighbour, its own as often).
void smooth_over_mesh(const mesh::Triangles& triangles, int passes, std::vector<double>& value) {
  std::vector<double> sum(value.size()), count(value.size());
  for (int pass = 0; pass < passes; ++pass) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(count.begin(), count.end(), 0.0);
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
      for (int a = 0; a < 3; ++a) {
        const auto i = static_cast<std::size_t>(triangles(t, a));
        for (int b = 0; b < 3; ++b) sum[i] += value[static_cast<std::size_t>(triangles(t, b))];
        count[i] += 3;
      }
    for (std::size_t i = 0; i < value.size(); ++i)
      if (count[i] > 0) value[i] = sum[i] / count[i];
  }
}

}  // namespace

double brace_target(std::string_view phoneme) {
  if (phoneme == "l") return -1.0;
  if (phoneme == "a") return 0.0;
  return 1.0;
}

double tongue_bracing(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params) {
  return std::clamp(blend_phoneme_rule(timeline, t_s, brace_target, 0.0, params), -1.0, 1.0);
}

double seal_target(std::string_view phoneme) {
  const text::Phoneme* p = text::find_phoneme(phoneme);
  if (p == nullptr) return 0.0;
  const bool closure = p->manner == text::Manner::stop || p->manner == text::Manner::affricate || p->manner == text::Manner::nasal;
  const bool coronal = !(phoneme == "b" || phoneme == "p" || phoneme == "m" || phoneme == "g" || phoneme == "k" || phoneme == "ng");
  return (closure && coronal) || phoneme == "s" ? 1.0 : 0.0;
}

double tongue_seal(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params) {
  return std::clamp(blend_phoneme_rule(timeline, t_s, seal_target, 0.0, params), 0.0, 1.0);
}

double groove_target(std::string_view phoneme) { return phoneme == "s" || phoneme == "sh" || phoneme == "x" ? 1.0 : 0.0; }

double tongue_groove(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params) {
  return std::clamp(blend_phoneme_rule(timeline, t_s, groove_target, 0.0, params), 0.0, 1.0);
}

double SideRig::ceiling_at(double x_mm, double y_mm) const {
  const double fx = (x_mm - origin_mm.x()) / kCell_mm, fy = (y_mm - origin_mm.y()) / kCell_mm;
  if (!(fx >= 0 && fy >= 0 && fx <= nx - 1 && fy <= ny - 1)) return kInf;
  const int ix = std::min(static_cast<int>(fx), nx - 2), iy = std::min(static_cast<int>(fy), ny - 2);
  const double tx = fx - ix, ty = fy - iy;
  auto at = [&](int a, int b) { return ceiling_mm[static_cast<std::size_t>(a * ny + b)]; };
  return (1 - tx) * ((1 - ty) * at(ix, iy) + ty * at(ix, iy + 1)) + tx * ((1 - ty) * at(ix + 1, iy) + ty * at(ix + 1, iy + 1));
}

SideRig side_rig(const mesh::Head& head, const RoofField& roof, const EpgLayout& epg, const std::vector<int>& moving_rows) {
  SideRig rig;
  const mesh::PartMesh* tongue = head.find(mesh::Part::tongue);
  if (tongue == nullptr || tongue->vertices_mm.rows() == 0 || roof.empty() || epg.empty()) return rig;
  // The line of the outer electrodes: per row, (x, |y|), front to back.
  std::vector<double> row_x, row_edge;
  for (const Electrode& e : epg.electrodes)
    if (e.column == 0) {
      row_x.push_back(e.position_mm.x());
      row_edge.push_back(std::abs(e.position_mm.y()));
    }
  if (row_x.size() <= std::max(kFrontRampTo, kSealRampTo)) return rig;
  const double front = row_x.front(), back = row_x.back();
  const auto edge_at = [&](double x) {
    if (x >= front) return row_edge.front();
    if (x <= back) return row_edge.back();
    const std::size_t k = static_cast<std::size_t>(std::ranges::find_if(row_x, [&](double r) { return r < x; }) - row_x.begin());
    const double t = (row_x[k - 1] - x) / (row_x[k - 1] - row_x[k]);
    return row_edge[k - 1] + t * (row_edge[k] - row_edge[k - 1]);
  };

  // The smooth ceiling: the roof above (x, y) with |y| held inside the outer electrodes' line, over the rows'
  // x range and a cell beyond.
  const double max_edge = *std::ranges::max_element(row_edge);
  rig.origin_mm = Eigen::Vector2d(std::floor(back) - kCell_mm, -std::ceil(max_edge));
  rig.nx = static_cast<int>(std::ceil(front + kCell_mm - rig.origin_mm.x())) + 1;
  rig.ny = static_cast<int>(-2 * rig.origin_mm.y()) + 1;
  if (rig.nx < 2 || rig.ny < 2) return SideRig{};  // a palate too small to brace against
  rig.edge_mm.resize(static_cast<std::size_t>(rig.nx));
  rig.ceiling_mm.assign(static_cast<std::size_t>(rig.nx * rig.ny), kInf);
  for (int ix = 0; ix < rig.nx; ++ix) {
    const double x = rig.origin_mm.x() + ix * kCell_mm;
    const double edge = edge_at(x);
    rig.edge_mm[static_cast<std::size_t>(ix)] = edge;
    for (int iy = 0; iy < rig.ny; ++iy) {
      const double y = std::clamp(rig.origin_mm.y() + iy * kCell_mm, -edge, edge);
      rig.ceiling_mm[static_cast<std::size_t>(ix * rig.ny + iy)] = roof.ceiling_at(x, y);
    }
  }

  // The side weights of the rest tongue, smoothed over its mesh.
  const Points& tv = tongue->vertices_mm;
  const double tx0 = std::floor(tv.col(0).minCoeff());
  const int tn = static_cast<int>(std::ceil(tv.col(0).maxCoeff() - tx0)) + 1;
  const Columns columns = tongue_columns(tv, tx0, tn);
  const auto column_of = [&](int i) {
    return static_cast<std::size_t>(std::clamp(static_cast<int>(std::lround((tv(i, 0) - tx0) / kCell_mm)), 0, tn - 1));
  };
  // Upper part and back ramp, then each front ramp; each smoothed.
  std::vector<double> open(static_cast<std::size_t>(tv.rows()), 0.0), sealed(open.size(), 0.0);
  for (const int i : moving_rows) {
    const std::size_t c = column_of(i);
    const double height = columns.top[c] - columns.bottom[c];
    if (!(columns.half_width[c] > 0 && height > 0)) continue;
    const auto u = static_cast<std::size_t>(i);
    const double x = tv(i, 0);
    const double base = smoothstep(kUpperFrom, kUpperTo, (tv(i, 2) - columns.bottom[c]) / height) *
                        smoothstep(back - kCell_mm, back + kPalateBackRamp_mm, x);
    open[u] = base * smoothstep(row_x[kFrontRampFrom], row_x[kFrontRampTo], x);
    sealed[u] = base * smoothstep(row_x[kSealRampFrom], row_x[kSealRampTo], x);
  }
  smooth_over_mesh(tongue->triangles, kSmoothingPasses, open);
  smooth_over_mesh(tongue->triangles, kSmoothingPasses, sealed);
  for (const int i : moving_rows) {
    const double w = columns.half_width[column_of(i)];
    const double lateral = w > 0 ? smoothstep(kSideFrom, kSideTo, std::abs(tv(i, 1)) / w) : 0.0;
    const auto u = static_cast<std::size_t>(i);
    const double s = open[u] * lateral, s_seal = sealed[u] * lateral;
    if (std::max(s, s_seal) > 1e-3) {
      rig.rows.push_back(i);
      rig.weight.push_back(s);
      rig.seal_weight.push_back(s_seal);
    }
  }
  return rig;
}

std::size_t brace_sides(const SideRig& rig, double bracing, double seal, Eigen::Ref<Points> tongue_mm) {
  if (bracing == 0.0 || rig.empty()) return 0;
  std::size_t moved = 0;
  for (std::size_t k = 0; k < rig.rows.size(); ++k) {
    const Eigen::Index i = rig.rows[k];
    const double bs = bracing * (rig.weight[k] + seal * (rig.seal_weight[k] - rig.weight[k]));
    if (bs == 0.0) continue;
    if (bracing < 0) {
      tongue_mm(i, 2) += bs * kLateralDrop_mm;
      ++moved;
      continue;
    }
    const double x = tongue_mm(i, 0), y = tongue_mm(i, 1);
    const double fx = (x - rig.origin_mm.x()) / kCell_mm;
    if (!(fx >= 0 && fx <= rig.nx - 1)) continue;
    const auto ix = static_cast<std::size_t>(std::lround(fx));
    const double edge = rig.edge_mm[ix];
    const double f = smoothstep(0.0, kFullBrace, bs);
    const double spread_y = std::abs(y) < edge && y != 0.0 ? y + std::copysign(f * kSideSpread * (edge - std::abs(y)), y) : y;
    const double gap = rig.ceiling_at(x, spread_y) - kBraceClearance_mm - tongue_mm(i, 2);
    if (!std::isfinite(gap)) continue;
    tongue_mm(i, 1) = spread_y;
    if (gap > 0) tongue_mm(i, 2) += f * gap;
    ++moved;
  }
  return moved;
}

}  // namespace fayin::deform
