#include "mesh/default_head.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "mesh/geometry.hpp"
#include "mesh/landmarks.hpp"
#include "mesh/tube.hpp"

namespace fayin::mesh {
namespace {

using Eigen::Vector3d;
using synth::Sensor;
constexpr double kPi = std::numbers::pi;

Vector3d rest(const synth::Pose& p, Sensor s) { return p.row(static_cast<int>(s)).transpose(); }

// sign(c) |c|^e: e < 1 squares a circle off into a superellipse.
double super(double c, double e) { return std::copysign(std::pow(std::abs(c), e), c); }

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// The mouth as the rest pose places it.
struct Mouth {
  double half_width = 25.0;  // corner to midline, mm
  double centre_y = 0.0;
  double corner_x = 0.0;
  double line_z = -2.0;   // where the lips meet
  Vector3d upper, lower;  // the lip sensors
};

Mouth mouth_of(const synth::Pose& p) {
  Mouth m;
  const Vector3d r = rest(p, Sensor::right_lip_corner), l = rest(p, Sensor::left_lip_corner);
  m.half_width = std::max(10.0, 0.5 * (l.y() - r.y()));
  m.centre_y = 0.5 * (l.y() + r.y());
  m.corner_x = 0.5 * (l.x() + r.x());
  m.line_z = 0.5 * (l.z() + r.z());
  m.upper = rest(p, Sensor::upper_lip);
  m.lower = rest(p, Sensor::lower_lip);
  return m;
}

// Half the lip gap at rest: the lips nearly touch (the test requires < 2 mm) but do not intersect.
constexpr double kLipHalfGapMm = 0.4;

// A lip: a loft from corner to corner around the teeth. Its cross-section (sagittal at the midline) is a
// rounded box tapering to a point at each corner.
struct LipShape {
  double front_x = 12.0;     // anterior-most point at the midline
  double half_thick = 4.8;   // x
  double half_height = 8.0;  // z
  double edge_z = -1.6;      // the vermilion edge facing the other lip
  double sign = 1.0;         // +1 upper lip (extends up from edge_z), -1 lower lip
};

struct LipFrame {
  Vector3d centre, out, up;
  double t, h;
};

LipFrame lip_frame(const Mouth& m, const LipShape& s, double u) {
  const double taper = std::sqrt(std::max(0.0, 1.0 - u * u));
  const double centre_mid = s.front_x - s.half_thick;
  LipFrame f;
  f.t = s.half_thick * taper;
  f.h = s.half_height * taper;
  const double y = m.centre_y + m.half_width * u;
  const double x = m.corner_x + (centre_mid - m.corner_x) * (1.0 - u * u);
  f.centre = Vector3d(x, y, s.edge_z + s.sign * f.h);
  // Horizontal outward normal of the arc x(y).
  const double dxdy = -2.0 * (centre_mid - m.corner_x) * u / m.half_width;
  f.out = Vector3d(1.0, -dxdy, 0.0).normalized();
  f.up = Vector3d::UnitZ();
  return f;
}

Vector3d lip_point(const LipFrame& f, double angle, double scale = 1.0) {
  return f.centre + scale * (f.t * super(std::cos(angle), 0.8) * f.out + f.h * super(std::sin(angle), 0.8) * f.up);
}

PartMesh lip(Part part, const Mouth& m, const LipShape& s) {
  constexpr int kStations = 60, kAround = 32;
  std::vector<Ring> rings;
  for (int k = 1; k < kStations; ++k) {
    const double u = -std::cos(kPi * k / kStations);
    const LipFrame f = lip_frame(m, s, u);
    Ring r;
    for (int i = 0; i < kAround; ++i) r.push_back(lip_point(f, 2.0 * kPi * i / kAround));
    rings.push_back(std::move(r));
  }
  const Vector3d right(m.corner_x, m.centre_y - m.half_width, s.edge_z);
  const Vector3d left(m.corner_x, m.centre_y + m.half_width, s.edge_z);
  return tube(part, rings, right, left);
}

LipShape upper_lip_shape(const Mouth& m) {
  LipShape s;
  s.edge_z = m.line_z + kLipHalfGapMm;
  s.sign = 1.0;
  s.front_x = m.upper.x();
  s.half_thick = 4.8;
  // The sensor sits a little below the lip's widest point, on the vermilion.
  s.half_height = std::max(4.0, 0.8 * (m.upper.z() - s.edge_z));
  return s;
}

LipShape lower_lip_shape(const Mouth& m) {
  LipShape s;
  s.edge_z = m.line_z - kLipHalfGapMm;
  s.sign = -1.0;
  s.front_x = m.lower.x();
  s.half_thick = 5.0;
  s.half_height = std::max(4.0, 0.85 * (s.edge_z - m.lower.z()));
  return s;
}

// --- teeth ------------------------------------------------------------------------------------------

struct ToothSize {
  double width, thick, height;  // mesio-distal, labio-lingual, crown + visible root (mm)
  bool bladed;                  // incisors and canines thin towards the edge
};

// Central incisor to second molar (adult, after Wheeler's dental anatomy tables, rounded).
constexpr std::array<ToothSize, 7> kUpperTeeth = {{{8.5, 7.0, 12.0, true},
                                                   {6.5, 6.0, 11.0, true},
                                                   {7.5, 8.0, 12.5, true},
                                                   {7.0, 9.0, 10.0, false},
                                                   {6.5, 9.0, 9.5, false},
                                                   {10.0, 11.0, 9.0, false},
                                                   {9.0, 10.5, 8.5, false}}};
constexpr std::array<ToothSize, 7> kLowerTeeth = {{{5.5, 5.5, 10.5, true},
                                                   {6.0, 6.0, 10.5, true},
                                                   {7.0, 7.5, 12.0, true},
                                                   {7.0, 7.5, 10.0, false},
                                                   {7.0, 8.0, 9.5, false},
                                                   {11.0, 10.5, 9.0, false},
                                                   {10.5, 10.0, 8.5, false}}};

// A dental arch: the labial/buccal line x = x0 - depth (y / half_width)^2, incisal/occlusal edge rising
// from edge_front_z to edge_back_z.
struct Arch {
  double x0, depth, half_width, edge_front_z, edge_back_z;
  double sign;  // +1 upper (crowns extend up from the edge), -1 lower
};

constexpr Arch kUpperArch{0.0, 45.0, 25.0, 0.0, 2.5, 1.0};
// Lower incisors just behind and below the upper ones; teeth slightly apart at rest (freeway space).
constexpr Arch kLowerArch{-3.5, 41.0, 23.0, -1.0, 1.0, -1.0};

double arch_x(const Arch& a, double y) { return a.x0 - a.depth * (y / a.half_width) * (y / a.half_width); }

// y on the arch at arc length s from the midline (numerically).
double arch_y_at_length(const Arch& a, double s) {
  constexpr int kSteps = 2000;
  double len = 0.0;
  const double dy = a.half_width * 1.2 / kSteps;
  for (int i = 0; i < kSteps; ++i) {
    const double y0 = i * dy, y1 = y0 + dy;
    const double seg = std::hypot(arch_x(a, y1) - arch_x(a, y0), dy);
    if (len + seg >= s) return y0 + dy * (s - len) / seg;
    len += seg;
  }
  return a.half_width * 1.2;
}

double arch_length(const Arch& a, double y_end) {
  constexpr int kSteps = 2000;
  double len = 0.0;
  const double dy = y_end / kSteps;
  for (int i = 0; i < kSteps; ++i) len += std::hypot(arch_x(a, (i + 1) * dy) - arch_x(a, i * dy), dy);
  return len;
}

// A superellipsoid tooth between edge (incisal/occlusal) and the gum, md = mesio-distal axis,
// out = labial/buccal axis.
PartMesh tooth(Part part, const Vector3d& centre, const Vector3d& md, const Vector3d& out, const ToothSize& t, double vertical_sign) {
  constexpr int kLat = 12, kLon = 16;
  std::vector<Ring> rings;
  for (int j = 1; j < kLat; ++j) {
    const double beta = -kPi / 2 + kPi * j / kLat;
    const double v = super(std::sin(beta), 0.7);  // -1 at the edge, +1 at the gum
    const double radial = super(std::cos(beta), 0.7);
    const double blade = t.bladed ? 0.45 + 0.55 * smoothstep(-1.0, 0.2, v) : 1.0;
    Ring r;
    for (int i = 0; i < kLon; ++i) {
      const double lam = 2.0 * kPi * i / kLon;
      r.push_back(centre +
                  radial * (0.5 * t.width * super(std::cos(lam), 0.6) * md + 0.5 * t.thick * blade * super(std::sin(lam), 0.6) * out) +
                  vertical_sign * 0.5 * t.height * v * Vector3d::UnitZ());
    }
    rings.push_back(std::move(r));
  }
  const Vector3d edge = centre - vertical_sign * 0.5 * t.height * Vector3d::UnitZ();
  const Vector3d gum = centre + vertical_sign * 0.5 * t.height * Vector3d::UnitZ();
  return tube(part, rings, edge, gum);
}

PartMesh dentition(Part part, const Arch& a, const std::array<ToothSize, 7>& sizes) {
  double total = 0.0;
  for (const ToothSize& t : sizes) total += t.width;
  const double length = arch_length(a, a.half_width);
  const double scale = length / total;
  PartMesh m;
  m.part = part;
  for (double side : {-1.0, 1.0}) {
    double s = 0.0;
    for (const ToothSize& size : sizes) {
      ToothSize t = size;
      t.width *= scale * 0.97;  // small contact gaps between neighbours
      const double sc = s + 0.5 * size.width * scale;
      s += size.width * scale;
      const double y = arch_y_at_length(a, sc);
      const double dxdy = -2.0 * a.depth * y / (a.half_width * a.half_width);
      const Vector3d md = Vector3d(side * dxdy, 1.0, 0.0).normalized() * side;  // along the arch, away from midline
      Vector3d out(1.0, -dxdy, 0.0);
      out.y() *= side;
      out.normalize();
      const double edge_z = a.edge_front_z + (a.edge_back_z - a.edge_front_z) * std::pow(sc / length, 1.5);
      const Vector3d labial(arch_x(a, y), side * y, edge_z);
      const Vector3d centre = labial - 0.5 * t.thick * out + a.sign * 0.5 * t.height * Vector3d::UnitZ();
      append(m, tooth(part, centre, md, out, t, a.sign));
    }
  }
  return m;
}

// --- jaw ----------------------------------------------------------------------------------------------

// The mandible's condyles; the jaw hinge is the midpoint of their axis.
constexpr double kCondyleX = -75.0, kCondyleY = 50.0, kCondyleZ = 25.0;

// A loft of superelliptic sections along a spline; a(u), b(u) half-axes along frame axes e1(u), e2(u).
template <class Section>
PartMesh loft(Part part, const Spline& path, int stations, int around, Section section, bool round_ends) {
  std::vector<Ring> rings;
  for (int k = 0; k < stations; ++k) {
    const double u = round_ends ? 0.5 - 0.5 * std::cos(kPi * (k + 1) / (stations + 1)) : static_cast<double>(k) / (stations - 1);
    const Vector3d c = path.at(u);
    const Vector3d t = path.tangent(u);
    const auto [e1, a, e2, b] = section(u, t);
    Ring r;
    for (int i = 0; i < around; ++i) {
      const double ang = 2.0 * kPi * i / around;
      r.push_back(c + a * super(std::cos(ang), 0.8) * e1 + b * super(std::sin(ang), 0.8) * e2);
    }
    rings.push_back(std::move(r));
  }
  return tube(part, rings, path.at(0.0), path.at(1.0));
}

PartMesh jaw() {
  PartMesh m;
  m.part = Part::jaw;
  // Body: gonial angle to gonial angle through the chin, under the lower teeth.
  std::vector<Vector3d> body;
  const std::array<std::array<double, 3>, 6> half = {
      {{-71, 45, -31}, {-60, 34, -25}, {-44, 23.5, -21}, {-27, 19, -20}, {-12, 12, -22}, {-5.5, 0, -24}}};
  for (const auto& p : half) body.emplace_back(p[0], -p[1], p[2]);
  for (int i = static_cast<int>(half.size()) - 2; i >= 0; --i)
    body.emplace_back(half[static_cast<std::size_t>(i)][0], half[static_cast<std::size_t>(i)][1], half[static_cast<std::size_t>(i)][2]);
  const Spline body_path(body);
  append(m, loft(
                Part::jaw, body_path, 110, 32,
                [](double u, const Vector3d& t) {
                  const double c = std::abs(2.0 * u - 1.0);  // 0 at the chin, 1 at the angles
                  const Vector3d up = Vector3d::UnitZ();
                  const Vector3d out = t.cross(up).normalized();
                  const double h = 15.0 - 6.0 * c;  // tall symphysis, lower body towards the angle
                  const double w = 6.5 - 1.5 * c;
                  return std::tuple{out, w, up, h};
                },
                true));
  // Rami up to the condyles, and the condylar heads.
  for (double side : {-1.0, 1.0}) {
    const Spline ramus({Vector3d(-70, side * 44.5, -33), Vector3d(-71, side * 46.5, -12), Vector3d(-73, side * 48.5, 6),
                        Vector3d(kCondyleX, side * kCondyleY, kCondyleZ - 2.0)});
    append(m, loft(
                  Part::jaw, ramus, 40, 28,
                  [](double u, const Vector3d& t) {
                    const Vector3d a = (Vector3d::UnitX() - Vector3d::UnitX().dot(t) * t).normalized();
                    const Vector3d b = t.cross(a).normalized();
                    return std::tuple{a, 15.0 - 7.0 * u * u, b, 4.5 - 1.0 * u};
                  },
                  true));
    std::vector<Ring> rings;
    constexpr int kLat = 12, kLon = 20;
    const Vector3d c(kCondyleX, side * kCondyleY, kCondyleZ);
    for (int j = 1; j < kLat; ++j) {
      const double beta = -kPi / 2 + kPi * j / kLat;
      Ring r;
      for (int i = 0; i < kLon; ++i) {
        const double lam = 2.0 * kPi * i / kLon;
        r.push_back(c + Vector3d(5.5 * std::cos(beta) * std::cos(lam), 10.0 * std::cos(beta) * std::sin(lam), 4.5 * std::sin(beta)));
      }
      rings.push_back(std::move(r));
    }
    append(m, tube(Part::jaw, rings, c - Vector3d(0, 0, 4.5), c + Vector3d(0, 0, 4.5)));
  }
  return m;
}

Vector3d centroid(const Ring& r) {
  Vector3d c = Vector3d::Zero();
  for (const Vector3d& p : r) c += p;
  return c / static_cast<double>(r.size());
}

// --- palate and velum ---------------------------------------------------------------------------------

constexpr double kPalateFrontX = -7.5, kPalateBackX = -47.0;

double palate_half_width(double x) {
  const double y_arch = kUpperArch.half_width * std::sqrt(std::max(0.0, (kUpperArch.x0 - x) / kUpperArch.depth));
  return 0.62 * y_arch + 1.0;
}
// The midline of the palate's oral surface, z above the incisal edge, from VocalTractLab's MRI-fitted speaker
// JD3 (Birkholz 2013; ../shared/reference/vocaltractlab/JD3.speaker, read, not copied). Its upper jaw is nine
// ribs at x = 0.2 ... 4.7 cm, each rising palate_height = 1.3 ... 0 cm above the tooth line; the front rib (4.7)
// is the incisors' lingual gum line, 0.8 cm above the incisal edge, which by VocalTractLab's construction of the
// teeth lies 6.5-8.5 mm in front of it (docs/head.md); fayin takes 7.5, as data/default_speaker/derive_targets.py
// does. So at x = -7.5, -9, -13, -19.5, -26.5, -36.5,
// -45.5 mm the midline is 8, 9.5, 15, 22, 24, 22.3, 19.5 mm up. The dip at -45.5 (JD3's p1, a lateral rib,
// 1.5 mm) is smoothed out, and the back end keeps the velum's attachment (20.5 at -47). The rise from -7.5 to
// -19.5 is the alveolar ridge; the vault is highest 26.5 mm behind the incisors.
double palate_mid_z(double x) {
  return interpolate({-47, -45.5, -36.5, -26.5, -19.5, -13, -9, -7.5}, {20.5, 21.0, 22.3, 24.0, 22.0, 15.0, 9.5, 8.0}, x);
}
// The nasal floor above the palate's midline: nearly level (the maxilla's, from the anterior nasal spine back),
// so the palate is thin under the vault (4 mm) and thick behind the incisors, where the alveolar process holds
// their roots (11 mm). The front is 19 mm up: above the incisors' crowns and the gum over them.
double nasal_floor_z(double x) { return interpolate({-47, -36.5, -26.5, -19.5, -13, -7.5}, {24.5, 26.3, 28.0, 26.0, 21.0, 19.0}, x); }
// The palate's edges, on the upper teeth's lingual gum line: 7.5 mm above the incisal edge behind the
// incisors (JD3's front rib is 8 at the midline), 9.5 at the molars, whose crowns stand on the rising
// occlusal plane.
double palate_edge_z(double x) { return interpolate({-47, -20, -7.5}, {9.5, 9.0, 7.5}, x); }

PartMesh hard_palate() {
  constexpr int kStations = 44, kAcross = 24;
  std::vector<Ring> rings;
  for (int k = 0; k < kStations; ++k) {
    const double x = kPalateFrontX + (kPalateBackX - kPalateFrontX) * k / (kStations - 1);
    const double half = palate_half_width(x), mid = palate_mid_z(x), edge = palate_edge_z(x);
    const double thick = std::max(4.0, nasal_floor_z(x) - mid);
    Ring r;
    for (int j = 0; j <= kAcross; ++j) {  // oral surface, right to left
      const double y = -half * std::cos(kPi * j / kAcross);
      const double q = std::max(0.0, 1.0 - (y / half) * (y / half));
      r.emplace_back(x, y, edge + (mid - edge) * std::pow(q, 0.7));
    }
    for (int j = kAcross; j >= 0; --j) {  // nasal surface, left to right
      const double y = -half * std::cos(kPi * j / kAcross);
      const double q = std::max(0.0, 1.0 - (y / half) * (y / half));
      r.emplace_back(x, y, edge + (mid - edge) * std::pow(q, 0.7) + 1.0 + (thick - 1.0) * std::sqrt(q));
    }
    rings.push_back(std::move(r));
  }
  // The front end is flat (it faces the gum, upper_gum()); the back end is rounded.
  return tube(Part::hard_palate, rings, centroid(rings.front()), centroid(rings.back()) - Vector3d(1.5, 0, 0));
}

// A gum: a band along a dental arch over the teeth's necks and roots, from the gum line away from the edge (up
// for the upper teeth, down for the lower). Its section (across the arch) runs from the labial gum line on the
// tooth, 1.2 mm proud of the tooth labially 2 mm beyond the line, on to labial_far proud at the band's far end,
// over it, back along the lingual side 0.4 mm proud, to the lingual gum line lingual_nearer closer to the edge than
// the labial one, and back through the tooth, which the gum covers beyond its gum line. Labial gum line: the
// crown's height from its edge (Wheeler's tables, rounded).
struct GumShape {
  Part part;
  const Arch& arch;
  const std::array<ToothSize, 7>& teeth;
  std::array<double, 7> crown;  // central incisor to second molar, mm
  double lingual_nearer;        // the lingual gum line this much closer to the edge than the labial one, mm
  double depth;                 // the band's extent from the labial gum line, mm
  double labial_far;            // how far proud of the tooth the labial face is at the band's far end, mm
};

PartMesh gum(const GumShape& g) {
  constexpr int kStations = 72, kAround = 24;
  constexpr double kLabialProud = 1.2, kLingualProud = 0.4;
  const Arch& a = g.arch;
  double total = 0.0;
  for (const ToothSize& t : g.teeth) total += t.width;
  const double length = arch_length(a, a.half_width);
  // The teeth's thickness and crown height by arc length from the midline (mm), at each tooth's centre.
  std::vector<double> at{0.0}, thick{g.teeth[0].thick}, crown{g.crown[0]};
  double s = 0.0;
  for (std::size_t i = 0; i < g.teeth.size(); ++i) {
    const double w = g.teeth[i].width * length / total;
    at.push_back(s + 0.5 * w);
    thick.push_back(g.teeth[i].thick);
    crown.push_back(g.crown[i]);
    s += w;
  }
  std::vector<Ring> rings;
  for (int k = 0; k < kStations; ++k) {
    const double arc = length * (2.0 * k / (kStations - 1) - 1.0);  // right end to left end
    const double side = arc < 0.0 ? -1.0 : 1.0, sa = std::abs(arc);
    const double y = arch_y_at_length(a, sa);
    const double dxdy = -2.0 * a.depth * y / (a.half_width * a.half_width);
    Vector3d out(1.0, -dxdy * side, 0.0);
    out.normalize();
    const double edge_z = a.edge_front_z + (a.edge_back_z - a.edge_front_z) * std::pow(sa / length, 1.5);
    // Heights along the teeth from their edge (a.sign: up for the upper teeth, down for the lower).
    const double t = interpolate(at, thick, sa), labial_line = interpolate(at, crown, sa);
    const double lingual_line = labial_line - g.lingual_nearer, far = labial_line + g.depth;
    // The section in (along out from the labial face, height), counter-clockwise seen along the arch for the
    // upper gum; the lower one's, mirrored in height, is walked backwards to keep its faces outward.
    std::array<Eigen::Vector2d, 6> corners = {{{0.0, labial_line},
                                               {kLabialProud, labial_line + 2.0},
                                               {g.labial_far, far},
                                               {-t - kLingualProud, far},
                                               {-t - kLingualProud, lingual_line + 1.5},
                                               {-t, lingual_line}}};
    for (Eigen::Vector2d& c : corners) c.y() = edge_z + a.sign * c.y();
    if (a.sign < 0) std::reverse(corners.begin() + 1, corners.end());
    double perimeter = 0.0;
    for (std::size_t i = 0; i < corners.size(); ++i) perimeter += (corners[(i + 1) % corners.size()] - corners[i]).norm();
    const Vector3d labial(arch_x(a, y), side * y, 0.0);
    Ring r;
    std::size_t edge = 0;
    double walked = 0.0;
    for (int i = 0; i < kAround; ++i) {
      const double at_length = perimeter * i / kAround;
      while ((corners[(edge + 1) % corners.size()] - corners[edge]).norm() + walked < at_length) {
        walked += (corners[(edge + 1) % corners.size()] - corners[edge]).norm();
        ++edge;
      }
      const Eigen::Vector2d& p = corners[edge];
      const Eigen::Vector2d d = corners[(edge + 1) % corners.size()] - p;
      const Eigen::Vector2d q = p + d * ((at_length - walked) / d.norm());
      r.push_back(labial + q.x() * out + q.y() * Vector3d::UnitZ());
    }
    rings.push_back(std::move(r));
  }
  return tube(g.part, rings, centroid(rings.front()), centroid(rings.back()));
}

// The upper gum: its lingual gum line 2 mm closer to the edge (JD3's palate meets its incisors 8 mm above their
// edge; a central incisor's labial crown is 10 mm), its band 8 mm beyond the labial line (18 mm over the incisors,
// below the nasal floor's 19). At the midline its lingual face stops 0.1 mm ahead of the palate's flat front, so
// that the two are separate shells in the midsagittal section. Part of the hard palate, whose tissue it is
// (mucosa over bone). Labial crowns 10 mm at the central incisors, 7 at the molars.
PartMesh upper_gum() { return gum({Part::hard_palate, kUpperArch, kUpperTeeth, {10.0, 9.0, 10.0, 8.0, 7.5, 7.0, 7.0}, 2.0, 8.0, 1.2}); }

// The lower gum (its own part, turning with the jaw): labial crowns 9 mm at the central incisors, 11 at the
// canines, 7 at the second molars (Wheeler's mandibular tables, rounded); the lingual gum line 1 mm closer to the
// edge, the band 6 mm beyond the labial line, its labial face 3 mm proud of the tooth there so that it covers the
// mandible's top, which stands up to 4.5 mm in front of the incisors' roots (jaw()). The 1, 6 and 3 mm are
// engineering choices, set to the default head's jaw, not measured.
PartMesh lower_gum() { return gum({Part::lower_gum, kLowerArch, kLowerTeeth, {9.0, 9.5, 11.0, 8.5, 8.0, 7.5, 7.0}, 1.0, 6.0, 3.0}); }

PartMesh velum() {
  // From the palate's back end (its midline 20.5 mm up, 4 mm thick) down and back to the uvula.
  const Spline path({Vector3d(kPalateBackX + 0.5, 0, 22.0), Vector3d(-53, 0, 18.0), Vector3d(-59, 0, 11.0), Vector3d(-63, 0, 3.5),
                     Vector3d(-65, 0, -3.0), Vector3d(-65.5, 0, -8.5)});
  return loft(
      Part::velum, path, 40, 24,
      [](double u, const Vector3d& t) {
        const Vector3d w = Vector3d::UnitY();
        const Vector3d n = w.cross(t).normalized();
        const double half_w = interpolate({0.0, 0.35, 0.6, 0.72, 0.85, 1.0}, {16.0, 13.5, 8.0, 4.5, 3.8, 3.0}, u);
        const double half_t = interpolate({0.0, 0.5, 0.72, 1.0}, {4.5, 4.0, 3.6, 3.2}, u);
        // The uvula ends in a round tip.
        const double q = std::clamp((u - 0.88) / 0.12, 0.0, 1.0);
        const double tip = std::sqrt(std::max(0.0, 1.0 - q * q));
        return std::tuple{w, half_w * tip, n, half_t * tip};
      },
      true);
}

// --- tongue -------------------------------------------------------------------------------------------

// The midsagittal outline through the three tongue sensors, swept laterally: each lateral angle phi
// shrinks the outline towards its centre by cos(phi)^0.35 (a full, flat-sided tongue) and sets
// y = W(x) sin(phi). The midline ring (phi = 0) is the outline itself, so the sensors lie on it.
// How far from the midline the tongue may reach at (x, z): the smallest |y| of the lower teeth's and the
// jaw's vertices within kWallReachMm in x and z, less kWallMarginMm, so that the tongue lies lingual to the
// dental arch and medial to the mandible. Unbounded where neither is near.
class LingualWall {
 public:
  LingualWall(std::initializer_list<const PartMesh*> obstacles) : cells_(static_cast<std::size_t>(kNx * kNz), kOpen) {
    for (const PartMesh* m : obstacles)
      for (Eigen::Index i = 0; i < m->vertices_mm.rows(); ++i) {
        const int cx = cell_x(m->vertices_mm(i, 0)), cz = cell_z(m->vertices_mm(i, 2));
        for (int dx = -kReach; dx <= kReach; ++dx)
          for (int dz = -kReach; dz <= kReach; ++dz) {
            if (cx + dx < 0 || cx + dx >= kNx || cz + dz < 0 || cz + dz >= kNz) continue;
            double& c = cells_[static_cast<std::size_t>((cx + dx) * kNz + cz + dz)];
            c = std::min(c, std::abs(m->vertices_mm(i, 1)));
          }
      }
  }
  double limit_mm(double x, double z) const {
    const int cx = cell_x(x), cz = cell_z(z);
    if (cx < 0 || cx >= kNx || cz < 0 || cz >= kNz) return kOpen;
    return std::max(0.5, cells_[static_cast<std::size_t>(cx * kNz + cz)] - kWallMarginMm);
  }

 private:
  static constexpr double kX0 = -100.0, kZ0 = -60.0, kOpen = 1e9, kWallMarginMm = 2.5;
  static constexpr int kNx = 120, kNz = 100, kReach = 4;  // 1 mm cells; kWallReachMm = 4
  static int cell_x(double x) { return static_cast<int>(std::floor(x - kX0)); }
  static int cell_z(double z) { return static_cast<int>(std::floor(z - kZ0)); }
  std::vector<double> cells_;
};

// |y| = w below the wall, saturating smoothly (and monotonically in w) to the wall's limit.
// Where the apex lies relative to the tip sensor at rest (mm): forward and down, behind the lower incisors.
const Vector3d kRestApexFromTip(1.0, 0.0, -2.5);

double within_wall(double w, double limit) { return limit >= 1e8 ? w : limit * std::tanh(w / limit); }

PartMesh tongue(const synth::Pose& p, const LingualWall& wall) {
  const Vector3d t1 = rest(p, Sensor::tongue_tip), t2 = rest(p, Sensor::tongue_body), t3 = rest(p, Sensor::tongue_root);
  auto xz = [](double x, double z) { return Vector3d(x, 0.0, z); };
  // The tip sensor sits on the blade a few mm behind the apex (data/default_speaker/SOURCES.md); at rest the
  // apex lies low behind the lower incisors, kRestApexFromTip ahead of and below the sensor, and the tongue
  // is thin there: a tip and a blade, not a rounded front.
  const Vector3d apex = t1 + kRestApexFromTip;
  const Spline outline({apex, xz(0.5 * (apex.x() + t1.x()) + 0.4, 0.5 * (apex.z() + t1.z()) + 0.3), xz(t1.x(), t1.z()),
                        xz(0.5 * (t1.x() + t2.x()), std::max(t1.z(), t2.z()) + 0.3), xz(t2.x(), t2.z()),
                        xz(0.5 * (t2.x() + t3.x()), 0.5 * (t2.z() + t3.z()) + 2.5), xz(t3.x(), t3.z()), xz(t3.x() - 6.0, t3.z() - 9.0),
                        xz(t3.x() - 8.5, t3.z() - 19.0), xz(-54, -31), xz(-40, -32), xz(-24, -28), xz(-15, -18),
                        xz(t1.x() - 1.5, t1.z() - 8.0), xz(apex.x() - 1.8, apex.z() - 2.4)},
                       true);
  constexpr int kAround = 72, kLateral = 31;  // odd: the midline is a ring
  const std::vector<Vector3d> o = outline.resample(kAround);
  Vector3d c = Vector3d::Zero();
  for (const Vector3d& q : o) c += q;
  c /= static_cast<double>(o.size());
  auto half_width = [](double x) { return interpolate({-60, -45, -30, -18, -11, -6}, {15.0, 17.5, 18.0, 15.0, 9.5, 6.0}, x); };
  std::vector<Ring> rings;
  for (int j = 0; j < kLateral; ++j) {
    const double phi = -kPi / 2 + kPi * (j + 1) / (kLateral + 1);
    const double k = std::pow(std::cos(phi), 0.35);
    Ring r;
    for (const Vector3d& q : o) {
      Vector3d v = c + k * (q - c);
      const double w = half_width(q.x()) * std::sin(phi);
      v.y() = std::copysign(within_wall(std::abs(w), wall.limit_mm(v.x(), v.z())), w);
      r.push_back(v);
    }
    rings.push_back(std::move(r));
  }
  const double cap = within_wall(half_width(c.x()), wall.limit_mm(c.x(), c.z()));
  return tube(Part::tongue, rings, Vector3d(c.x(), -cap, c.z()), Vector3d(c.x(), cap, c.z()));
}

// --- face ---------------------------------------------------------------------------------------------

// The head as a star-shaped implicit surface around kHeadCentre: at height z its section is a
// superellipse spanning x in [back(z), front(z)] and y in [-half_width(z), half_width(z)].
const Vector3d kHeadCentre(-75.0, 0.0, 55.0);
const std::vector<double> kProfileZ = {-58, -52, -45, -35, -20, -5, 10, 20, 40, 60, 75, 100, 130, 155, 170, 178, 181};
const std::vector<double> kFrontX = {-30, 0, 9, 12, 10, 11, 13, 14, 10, 3, 12, 10, -5, -30, -55, -75, -88};
const std::vector<double> kBackX = {-60, -75, -100, -125, -145, -158, -166, -171, -176, -178, -178, -175, -165, -145, -120, -100, -88};
const std::vector<double> kHalfWidth = {2, 24, 40, 52, 58, 62, 65, 68, 72, 74, 75, 75, 72, 62, 45, 22, 0};

double head_field(const Vector3d& p) {
  if (p.z() <= kProfileZ.front() || p.z() >= kProfileZ.back()) return 2.0;
  const double f = interpolate(kProfileZ, kFrontX, p.z()), b = interpolate(kProfileZ, kBackX, p.z());
  const double w = std::max(0.1, interpolate(kProfileZ, kHalfWidth, p.z()));
  const double xc = 0.5 * (f + b), a = std::max(0.1, 0.5 * (f - b));
  const double dx = (p.x() - xc) / a;
  const double ex = dx > 0 ? 2.6 : 2.0;  // a flatter face than back of the head
  return std::pow(std::abs(dx), ex) + std::pow(std::abs(p.y()) / w, 2.2);
}

// Distance from kHeadCentre to the skin along unit direction d: march, then bisect.
double head_radius(const Vector3d& d) {
  double lo = 0.0, hi = 0.0;
  for (double t = 2.0; t < 400.0; t += 2.0)
    if (head_field(kHeadCentre + t * d) >= 1.0) {
      lo = t - 2.0;
      hi = t;
      break;
    }
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (head_field(kHeadCentre + mid * d) >= 1.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// Nose, eye sockets: displacements of the front of the face along x.
double face_relief_x(const Vector3d& p) {
  const double nose_amp = interpolate({10, 14, 18, 23, 40, 55, 62}, {0, 6, 19, 20, 9, 4, 0}, p.z());
  const double nose_w = interpolate({12, 16, 24, 40, 60}, {15, 13, 9, 7, 6}, p.z());
  const double nose = nose_amp * std::exp(-(p.y() / nose_w) * (p.y() / nose_w));
  const double eye = -7.0 * std::exp(-std::pow((std::abs(p.y()) - 32.0) / 13.0, 2) - std::pow((p.z() - 60.0) / 9.0, 2));
  return nose + eye;
}

PartMesh face(const Mouth& m) {
  const LipShape ul = upper_lip_shape(m), ll = lower_lip_shape(m);
  // The opening: a ring tucked just inside the lips' outer surfaces, so no gap shows.
  constexpr int kAround = 96, kRings = 56;
  std::vector<Vector3d> opening;
  for (int i = 0; i < kAround; ++i) {
    const double a = 2.0 * kPi * i / kAround;  // 0 at the left corner, pi/2 at the upper lip
    const double u = std::clamp(std::cos(a), -0.985, 0.985);
    const bool upper = std::sin(a) >= 0.0;
    const LipFrame f = lip_frame(m, upper ? ul : ll, u);
    // Where the lip's front turns to its root (about 55 degrees up or down from the front), inside it.
    opening.push_back(lip_point(f, upper ? 0.35 * kPi : -0.35 * kPi, 0.85) - 1.0 * f.out);
  }
  const Vector3d mouth_centre(m.corner_x + 4.0, m.centre_y, m.line_z);
  const Vector3d back = (kHeadCentre - mouth_centre).normalized();
  std::vector<Ring> rings;
  for (int r = 0; r < kRings; ++r) {
    const double v = std::pow(static_cast<double>(r) / kRings, 1.15);
    Ring ring;
    for (int i = 0; i < kAround; ++i) {
      const Vector3d d0 = (opening[static_cast<std::size_t>(i)] - kHeadCentre).normalized();
      // Great circle from the opening's direction towards the back pole, angle proportional to v.
      const double full = std::acos(std::clamp(d0.dot(back), -1.0, 1.0));
      const Vector3d axis_dir = (back - d0.dot(back) * d0).normalized();
      const double ang = full * v;
      const Vector3d d = std::cos(ang) * d0 + std::sin(ang) * axis_dir;
      Vector3d s = kHeadCentre + head_radius(d) * d;
      s.x() += face_relief_x(s) * smoothstep(-40.0, -10.0, s.x());
      const double blend = smoothstep(0.0, 0.07, v);
      ring.push_back((1.0 - blend) * opening[static_cast<std::size_t>(i)] + blend * s);
    }
    rings.push_back(std::move(ring));
  }
  const Vector3d pole = kHeadCentre + head_radius(back) * back;
  return tube(Part::face, rings, std::nullopt, pole, kHeadCentre);
}

}  // namespace

Head default_head(const synth::Pose& rest_mm) {
  const Mouth m = mouth_of(rest_mm);
  Head h;
  h.name = "default";
  h.parts.push_back(face(m));
  h.parts.push_back(lip(Part::upper_lip, m, upper_lip_shape(m)));
  h.parts.push_back(lip(Part::lower_lip, m, lower_lip_shape(m)));
  h.parts.push_back(dentition(Part::upper_teeth, kUpperArch, kUpperTeeth));
  h.parts.push_back(dentition(Part::lower_teeth, kLowerArch, kLowerTeeth));
  h.parts.push_back(jaw());
  h.parts.push_back(
      tongue(rest_mm, LingualWall{&h.parts[static_cast<std::size_t>(Part::lower_teeth)], &h.parts[static_cast<std::size_t>(Part::jaw)]}));
  h.parts.push_back(hard_palate());
  append(h.parts.back(), upper_gum());
  h.parts.push_back(velum());
  h.parts.push_back(lower_gum());
  h.landmarks = place_landmarks(h, rest_mm, kLandmarkPinRadiusMm);
  h.jaw_hinge_mm = Vector3d(kCondyleX, 0.0, kCondyleZ);
  h.jaw_axis = Vector3d::UnitY();
  return h;
}

}  // namespace fayin::mesh
