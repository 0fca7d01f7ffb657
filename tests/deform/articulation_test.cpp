// The synthesized clips of the paper's Table 1 texts on every test head: the tongue never crosses the roof
// of the mouth (checked against the palate's and upper teeth's triangles, by height and winding number) nor
// enters the lower teeth more than at rest, zh's tongue tip is retracted and raised against z's at their key frames
// (tip vertices and rendered side and front silhouettes), the jaw and velum rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "deform/head_fixture.hpp"
#include "deform/head_frame.hpp"
#include "deform/lips.hpp"
#include "embedded.hpp"
#include "mesh/geometry.hpp"
#include "mesh/render.hpp"
#include "pipeline/utterance.hpp"
#include "text/phoneme.hpp"

namespace fayin::deform {
namespace {

using mesh::Part;
using testing::bound_heads;

// The paper's Table 1 texts.
constexpr const char* kTable1[] = {"gē", "nē", "lē", "rī", "dē", "qī", "zī", "zhī", "hē", "xī", "cī", "chī", "sī", "shī"};
// How far below a roof triangle a tongue vertex must stay (the clamp keeps kTongueClearance_mm; the roof
// field is conservative, so anything at or below the true surface passes).
constexpr double kRoofTolerance_mm = 1e-9;

pipeline::Utterance utter(const std::string& text, synth::Model model, double fps) {
  pipeline::UtteranceRequest request;
  request.text = text;
  request.timing = pipeline::TimingSource::table;  // deterministic, no espeak-ng
  request.synthesis.model = model;
  request.synthesis.fps = fps;
  auto u = pipeline::synthesize_utterance(request, testing::test_speaker());
  EXPECT_TRUE(u) << text << ": " << (u ? "" : u.error().message);
  return u ? *u : pipeline::Utterance{};
}

// The roof surface's z above (x, y): the lowest palate or upper-teeth triangle whose projection contains it,
// found exactly (barycentric in the xy projection); triangles are bucketed in a coarse grid for speed only.
class Roof {
 public:
  explicit Roof(const mesh::Head& head) {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = Eigen::Vector2d::Constant(-1e9);
    for (Part p : {Part::hard_palate, Part::upper_teeth}) {
      const mesh::PartMesh* m = head.find(p);
      if (m == nullptr) continue;
      for (Eigen::Index t = 0; t < m->triangles.rows(); ++t) {
        Tri tri{
            m->vertices_mm.row(m->triangles(t, 0)), m->vertices_mm.row(m->triangles(t, 1)), m->vertices_mm.row(m->triangles(t, 2)), {}, {}};
        tri.lo = tri.a.head<2>().cwiseMin(tri.b.head<2>()).cwiseMin(tri.c.head<2>());
        tri.hi = tri.a.head<2>().cwiseMax(tri.b.head<2>()).cwiseMax(tri.c.head<2>());
        lo = lo.cwiseMin(tri.lo);
        hi = hi.cwiseMax(tri.hi);
        tris_.push_back(tri);
      }
    }
    origin_ = lo;
    n_ = ((hi - lo) / kBucket_mm).array().floor().cast<int>() + 1;
    buckets_.resize(static_cast<std::size_t>(n_.x() * n_.y()));
    for (std::size_t i = 0; i < tris_.size(); ++i) {
      const Eigen::Vector2i a = cell(tris_[i].lo), b = cell(tris_[i].hi);
      for (int x = a.x(); x <= b.x(); ++x)
        for (int y = a.y(); y <= b.y(); ++y) buckets_[static_cast<std::size_t>(x * n_.y() + y)].push_back(i);
    }
  }
  double above(const Eigen::Vector3d& q) const {
    double z = std::numeric_limits<double>::infinity();
    const Eigen::Vector2d d = (q.head<2>() - origin_) / kBucket_mm;
    if ((d.array() < 0).any() || d.x() >= n_.x() || d.y() >= n_.y()) return z;
    const Eigen::Vector2i c = cell(q.head<2>());
    for (std::size_t i : buckets_[static_cast<std::size_t>(c.x() * n_.y() + c.y())]) {
      const Tri& t = tris_[i];
      if ((q.head<2>().array() < t.lo.array()).any() || (q.head<2>().array() > t.hi.array()).any()) continue;
      const Eigen::Vector2d e1 = (t.b - t.a).head<2>(), e2 = (t.c - t.a).head<2>(), r = (q - t.a).head<2>();
      const double det = e1.x() * e2.y() - e1.y() * e2.x();
      if (std::abs(det) < 1e-12) continue;
      const double u = (r.x() * e2.y() - r.y() * e2.x()) / det, v = (e1.x() * r.y() - e1.y() * r.x()) / det;
      if (u < 0 || v < 0 || u + v > 1) continue;
      z = std::min(z, t.a.z() + u * (t.b.z() - t.a.z()) + v * (t.c.z() - t.a.z()));
    }
    return z;
  }

 private:
  static constexpr double kBucket_mm = 2.0;
  struct Tri {
    Eigen::Vector3d a, b, c;
    Eigen::Vector2d lo, hi;
  };
  Eigen::Vector2i cell(const Eigen::Vector2d& p) const {
    const Eigen::Vector2i c = ((p - origin_) / kBucket_mm).array().floor().cast<int>();
    return c.cwiseMax(0).cwiseMin(n_ - Eigen::Vector2i::Ones());
  }
  std::vector<Tri> tris_;
  Eigen::Vector2d origin_;
  Eigen::Vector2i n_;
  std::vector<std::vector<std::size_t>> buckets_;
};

// The closed shells of a part (one per tooth; the palate's plate and the gum), each with its bounding box and a
// grid of 2 mm columns over it holding the lowest and highest z of the triangles whose box overlaps the column:
// whether a point is inside one is decided by its generalised winding number (> 0.5, mesh/geometry.hpp), computed
// only where the point's column has triangles both above and below it. That skip is exact: from a point inside a
// closed shell the vertical rays up and down both leave it through a triangle over the point, whose box overlaps
// the point's column. Open components (a test head's sheet palate) have no inside and are left to the height
// check.
class Shells {
 public:
  Shells(const Points& vertices_mm, const mesh::Triangles& triangles) : vertices_(vertices_mm) {
    for (mesh::Triangles& t : mesh::components(triangles, vertices_mm.rows())) {
      if (mesh::boundary_edge_count(t) != 0) continue;
      Shell s{std::move(t), Eigen::Vector3d::Constant(1e9), Eigen::Vector3d::Constant(-1e9), 0, 0, {}};
      for (Eigen::Index f = 0; f < s.triangles.rows(); ++f)
        for (int k = 0; k < 3; ++k) {
          s.lo = s.lo.cwiseMin(vertices_mm.row(s.triangles(f, k)).transpose());
          s.hi = s.hi.cwiseMax(vertices_mm.row(s.triangles(f, k)).transpose());
        }
      s.nx = static_cast<int>(std::floor((s.hi.x() - s.lo.x()) / kColumn_mm)) + 1;
      s.ny = static_cast<int>(std::floor((s.hi.y() - s.lo.y()) / kColumn_mm)) + 1;
      s.columns.assign(static_cast<std::size_t>(s.nx * s.ny),
                       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
      for (Eigen::Index f = 0; f < s.triangles.rows(); ++f) {
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
        for (int k = 0; k < 3; ++k) {
          lo = lo.cwiseMin(vertices_mm.row(s.triangles(f, k)).transpose());
          hi = hi.cwiseMax(vertices_mm.row(s.triangles(f, k)).transpose());
        }
        for (int ix = s.column_x(lo.x()); ix <= s.column_x(hi.x()); ++ix)
          for (int iy = s.column_y(lo.y()); iy <= s.column_y(hi.y()); ++iy) {
            auto& [bottom, top] = s.columns[static_cast<std::size_t>(ix * s.ny + iy)];
            bottom = std::min(bottom, lo.z());
            top = std::max(top, hi.z());
          }
      }
      shells_.push_back(std::move(s));
    }
  }
  bool inside(const Eigen::Vector3d& p) const {
    return std::ranges::any_of(shells_, [&](const Shell& s) {
      if (!(p.array() >= s.lo.array()).all() || !(p.array() <= s.hi.array()).all()) return false;
      const auto& [bottom, top] = s.columns[static_cast<std::size_t>(s.column_x(p.x()) * s.ny + s.column_y(p.y()))];
      return p.z() >= bottom && p.z() <= top && mesh::winding_number(vertices_, s.triangles, p) > kInsideWinding;
    });
  }

 private:
  static constexpr double kInsideWinding = 0.5;
  static constexpr double kColumn_mm = 2.0;
  struct Shell {
    mesh::Triangles triangles;
    Eigen::Vector3d lo, hi;
    int nx, ny;
    std::vector<std::pair<double, double>> columns;  // nx * ny, (lowest, highest) z
    int column_x(double x) const { return std::clamp(static_cast<int>(std::floor((x - lo.x()) / kColumn_mm)), 0, nx - 1); }
    int column_y(double y) const { return std::clamp(static_cast<int>(std::floor((y - lo.y()) / kColumn_mm)), 0, ny - 1); }
  };
  const Points& vertices_;
  std::vector<Shell> shells_;
};

std::size_t part_index(const mesh::Head& head, Part part) {
  return static_cast<std::size_t>(std::find_if(head.parts.begin(), head.parts.end(), [&](const auto& p) { return p.part == part; }) -
                                  head.parts.begin());
}

// Tongue vertices inside the (posed) lower teeth.
std::size_t inside_count(const Points& tongue_mm, const Shells& shells) {
  std::size_t n = 0;
  for (Eigen::Index i = 0; i < tongue_mm.rows(); ++i) n += shells.inside(tongue_mm.row(i).transpose()) ? 1 : 0;
  return n;
}

TEST(Articulation, TheTongueNeverCrossesThePalateOrUpperTeethInTable1Texts) {
  // Every tongue vertex of every frame (25 fps, both models): at or below the lowest palate / upper-teeth
  // surface above it within kRoofTolerance_mm (a vertex that overlapped the roof at rest: no higher than
  // its rest height there), and inside none of their closed shells by winding number.
  for (const auto& h : bound_heads()) {
    const Roof roof(h.head);
    const std::size_t tongue = part_index(h.head, Part::tongue);
    const mesh::PartMesh& upper_teeth = testing::part_of(h.head, Part::upper_teeth);
    const mesh::PartMesh& palate = testing::part_of(h.head, Part::hard_palate);
    const Shells upper(upper_teeth.vertices_mm, upper_teeth.triangles);
    const Shells roof_shell(palate.vertices_mm, palate.triangles);
    const Points& rest = h.head.parts[tongue].vertices_mm;
    std::size_t clamped = 0, checked = 0, inside = 0;
    for (synth::Model model : {synth::Model::cm, synth::Model::paper}) {
      for (const char* text : kTable1) {
        const pipeline::Utterance u = utter(text, model, 25.0);
        HeadFrame frame;
        for (const FrameInput& in : frame_inputs(u.trajectories, u.timeline, JawFloor::vowels)) {
          deform_head(h.head, h.binding, in, frame);
          clamped += frame.clamped_vertices;
          const Points& x = frame.parts[tongue];
          for (Eigen::Index i = 0; i < x.rows(); ++i) {
            const Eigen::Vector3d p = x.row(i).transpose();
            const double rest_limit = h.binding.tongue_roof_rest_limit_mm[static_cast<std::size_t>(i)];
            ++checked;
            ASSERT_LE(p.z(), std::max(rest_limit, roof.above(p)) + kRoofTolerance_mm)
                << h.name << " " << text << " vertex " << i << " rest z " << rest(i, 2);
            const bool hit = upper.inside(p) || roof_shell.inside(p);
            inside += hit ? 1 : 0;
            EXPECT_FALSE(hit) << h.name << " " << text << " vertex " << i << " inside the upper teeth or palate";
          }
        }
      }
    }
    std::cout << "[ info ] " << h.name << ": " << checked << " tongue vertex positions checked, " << clamped << " clamped, "
              << h.binding.tongue_rest_overlaps << " rest overlaps of the roof, " << inside << " inside upper teeth or palate\n";
    EXPECT_GT(checked, 0u);
  }
}

TEST(Articulation, TheTongueEntersTheLowerTeethNoMoreThanAtRestInTable1Texts) {
  // Per frame (25 fps, both models) the tongue vertices inside the posed lower teeth (winding number > 0.5)
  // number no more than at rest: the jaw carries the tongue's floor and the floor lifts what it would sweep.
  for (const auto& h : bound_heads()) {
    const std::size_t tongue = part_index(h.head, Part::tongue);
    const std::size_t lower = part_index(h.head, Part::lower_teeth);
    const mesh::Triangles& teeth = h.head.parts[lower].triangles;
    const std::size_t at_rest = inside_count(h.head.parts[tongue].vertices_mm, Shells(h.head.parts[lower].vertices_mm, teeth));
    std::size_t most = 0, lifted = 0, frames = 0;
    for (synth::Model model : {synth::Model::cm, synth::Model::paper}) {
      for (const char* text : kTable1) {
        const pipeline::Utterance u = utter(text, model, 25.0);
        HeadFrame frame;
        for (const FrameInput& in : frame_inputs(u.trajectories, u.timeline, JawFloor::vowels)) {
          deform_head(h.head, h.binding, in, frame);
          ++frames;
          lifted += frame.lifted_vertices;
          const std::size_t n = inside_count(frame.parts[tongue], Shells(frame.parts[lower], teeth));
          most = std::max(most, n);
          EXPECT_LE(n, at_rest) << h.name << " " << text << " jaw " << frame.jaw_angle_rad << " rad";
        }
      }
    }
    std::cout << "[ info ] " << h.name << ": tongue vertices inside the lower teeth at rest " << at_rest << ", at most " << most << " over "
              << frames << " frames; " << lifted << " lifts\n";
    EXPECT_GT(frames, 0u);
  }
}

struct TipShape {
  double front_x = -1e9;  // the tip region's most anterior x (side view)
  double top_z = -1e9;    // its highest z (side and front view)
};

// The deformed head at the key frame of the utterance's first consonant: the frame in the segment farthest
// from rest over the sensors.
HeadFrame key_frame(const testing::BoundHead& h, const char* text) {
  const pipeline::Utterance u = utter(text, synth::Model::cm, 100.0);
  const synth::TimedPhoneme& consonant = u.timeline.phonemes.front();
  std::size_t key = 0;
  double farthest = -1;
  for (std::size_t f = 0; f < u.trajectories.frame_count(); ++f) {
    const double t = u.trajectories.time_s[f];
    if (t < consonant.start_s || t >= consonant.end_s) continue;
    const double d = u.trajectories.displacement_mm[f].norm();
    if (d > farthest) farthest = d, key = f;
  }
  HeadFrame frame;
  deform_head(h.head, h.binding, frame_inputs(u.trajectories, u.timeline, JawFloor::vowels)[key], frame);
  return frame;
}

// The tongue's tip region at the key frame: its vertices within 12 mm of the tip landmark and 0.25 mm of the
// midline at rest (the sides are braced against the roof, deform/tongue_sides.hpp; the midline follows the
// sensors).
TipShape tip_at_key_frame(const testing::BoundHead& h, const char* text) {
  const HeadFrame frame = key_frame(h, text);
  const mesh::Landmark* tip = nullptr;
  for (const auto& l : h.head.landmarks)
    if (l.sensor == synth::Sensor::tongue_tip) tip = &l;
  const std::size_t index = part_index(h.head, Part::tongue);
  const Points& rest = h.head.parts[index].vertices_mm;
  TipShape s;
  for (Eigen::Index i = 0; i < rest.rows(); ++i) {
    if ((rest.row(i) - rest.row(tip->vertex)).norm() > 12.0 || std::abs(rest(i, 1)) > 0.25) continue;
    s.front_x = std::max(s.front_x, frame.parts[index](i, 0));
    s.top_z = std::max(s.top_z, frame.parts[index](i, 2));
  }
  return s;
}

// The tongue's silhouette in one view, as a mask of the rendered pixels (0.25 mm per pixel, centred on the
// mouth), from the software rasterizer the mesh tests use.
struct Silhouette {
  int width = 0, height = 0;
  std::vector<bool> covered;
  int count() const { return static_cast<int>(std::count(covered.begin(), covered.end(), true)); }
};

Silhouette tongue_silhouette(const mesh::Head& rest, const HeadFrame& frame, const Eigen::Vector3d& view_dir) {
  mesh::Head posed = rest;
  for (std::size_t p = 0; p < posed.parts.size(); ++p) posed.parts[p].vertices_mm = frame.parts[p];
  constexpr int kSize = 320;
  const fayin::testing::Image image =
      fayin::testing::render(posed, view_dir, Eigen::Vector3d(-20, 0, 0), 0.25, kSize, kSize, {Part::tongue});
  const auto background = image.at(0, 0);
  Silhouette s{kSize, kSize, std::vector<bool>(static_cast<std::size_t>(kSize * kSize))};
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) s.covered[static_cast<std::size_t>(y * kSize + x)] = image.at(x, y) != background;
  return s;
}

int differing_pixels(const Silhouette& a, const Silhouette& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.covered.size(); ++i) n += a.covered[i] != b.covered[i];
  return n;
}

// The silhouette's most anterior column and highest row (side view: image x grows with head x, rows with -z).
std::pair<int, int> front_and_top(const Silhouette& s) {
  int front = -1, top = s.height;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      if (s.covered[static_cast<std::size_t>(y * s.width + x)]) front = std::max(front, x), top = std::min(top, y);
  return {front, top};
}

TEST(Articulation, ZiAndZhiSilhouettesDifferWhereThePaperSays) {
  // Side view (looking along +y) and front view (along -x) of the tongue alone at the key frames of zi and zhi.
  // The side silhouettes must differ by at least 8 mm^2 (128 pixels) and zhi's must reach at least 2 mm
  // (8 pixels) less far forward; the front views must differ too (the retroflex tip is higher and curled).
  for (const auto& h : bound_heads()) {
    const HeadFrame zi = key_frame(h, "zī");
    const HeadFrame zhi = key_frame(h, "zhī");
    const Silhouette zi_side = tongue_silhouette(h.head, zi, Eigen::Vector3d(0, 1, 0));
    const Silhouette zhi_side = tongue_silhouette(h.head, zhi, Eigen::Vector3d(0, 1, 0));
    const Silhouette zi_front = tongue_silhouette(h.head, zi, Eigen::Vector3d(-1, 0, 0));
    const Silhouette zhi_front = tongue_silhouette(h.head, zhi, Eigen::Vector3d(-1, 0, 0));
    ASSERT_GT(zi_side.count(), 1000) << h.name << ": the tongue is in view";
    const auto [zi_front_x, zi_top] = front_and_top(zi_side);
    const auto [zhi_front_x, zhi_top] = front_and_top(zhi_side);
    std::cout << "[ info ] " << h.name << ": side silhouettes differ in " << differing_pixels(zi_side, zhi_side) << " px, front in "
              << differing_pixels(zi_front, zhi_front) << " px; front column zi " << zi_front_x << " zhi " << zhi_front_x << ", top row zi "
              << zi_top << " zhi " << zhi_top << "\n";
    EXPECT_GE(differing_pixels(zi_side, zhi_side), 128) << h.name;
    EXPECT_LE(zhi_front_x, zi_front_x - 8) << h.name << ": zh's tip is retracted";
    EXPECT_LE(zhi_top, zi_top) << h.name << ": zh's tip is at least as high";
    EXPECT_GE(differing_pixels(zi_front, zhi_front), 64) << h.name;
  }
}

TEST(Articulation, ZhRaisesAndRetractsTheTongueTipAgainstZ) {
  // Paper §4 / Fig. 7: for zhi the tip rises towards the hard palate behind the alveolar ridge (apical
  // post-alveolar); for zi it stays forward behind the upper teeth. The default speaker's targets put zh's apex
  // 10.2 mm behind z's and on the roof (data/default_speaker/SOURCES.md): the tip region must be at least 5 mm
  // farther back and, on the default head, 5 mm higher (measured: 8.2 mm back, 15.7 mm up; front x -6.7 vs
  // -14.9, top z 7.9 vs 23.6). The ellipsoid test head's roof is 7.7 mm up, so both tips end on it there: zh's
  // may not be lower.
  constexpr double kMinRetraction_mm = 5.0;
  constexpr double kMinRaise_mm = 5.0;
  for (const auto& h : bound_heads()) {
    const TipShape zi = tip_at_key_frame(h, "zī");
    const TipShape zhi = tip_at_key_frame(h, "zhī");
    std::cout << "[ info ] " << h.name << ": tip front x zi " << zi.front_x << " zhi " << zhi.front_x << ", top z zi " << zi.top_z
              << " zhi " << zhi.top_z << "\n";
    EXPECT_LT(zhi.front_x, zi.front_x - kMinRetraction_mm) << h.name;
    EXPECT_GE(zhi.top_z, zi.top_z - 0.1) << h.name;
    if (h.name == "default") { EXPECT_GT(zhi.top_z, zi.top_z + kMinRaise_mm) << h.name; }
  }
}

// The vertical gap between the lips (mm; negative where they press into each other) within 2 mm of the lateral
// position y: the upper lip's lowest vertex there less the lower lip's highest.
double lip_gap_mm(const testing::BoundHead& h, const HeadFrame& frame, double y) {
  double upper = std::numeric_limits<double>::infinity(), lower = -std::numeric_limits<double>::infinity();
  for (Part p : {Part::upper_lip, Part::lower_lip}) {
    const Points& x = frame.parts[part_index(h.head, p)];
    for (Eigen::Index v = 0; v < x.rows(); ++v) {
      if (std::abs(x(v, 1) - y) > 2.0) continue;
      if (p == Part::upper_lip)
        upper = std::min(upper, x(v, 2));
      else
        lower = std::max(lower, x(v, 2));
    }
  }
  return upper - lower;
}

TEST(Articulation, TheLipClosureRuleDrawsTheLipSensorsToContactForBPM) {
  const auto upper = static_cast<Eigen::Index>(synth::Sensor::upper_lip), lower = static_cast<Eigen::Index>(synth::Sensor::lower_lip);
  synth::Pose open = synth::Pose::Random();
  open(upper, 2) = 1.5;
  open(lower, 2) = -0.5;  // 2 mm apart beyond rest
  synth::Pose same = open;
  close_lips(same, 0.0);
  EXPECT_EQ(same, open) << "no closure leaves the pose bit for bit";
  synth::Pose closed = open;
  close_lips(closed, 1.0);
  EXPECT_DOUBLE_EQ(closed(upper, 2) - closed(lower, 2), -kLipPress_mm);
  EXPECT_DOUBLE_EQ(closed(upper, 2) + closed(lower, 2), open(upper, 2) + open(lower, 2)) << "each lip moves half the way";
  synth::Pose others = closed;
  others(upper, 2) = open(upper, 2);
  others(lower, 2) = open(lower, 2);
  EXPECT_EQ(others, open) << "only the lips' z moves";
  synth::Pose pressed = open;
  pressed(upper, 2) = -2.0;
  pressed(lower, 2) = 1.0;
  synth::Pose kept = pressed;
  close_lips(kept, 1.0);
  EXPECT_EQ(kept, pressed) << "lips already past contact are left";

  const pipeline::Utterance u = utter("bā", synth::Model::cm, 100.0);
  ASSERT_GE(u.timeline.phonemes.size(), 2u);
  EXPECT_GT(lip_closure(u.timeline, u.timeline.phonemes[0].key_s), 0.8) << "b";
  EXPECT_LT(lip_closure(u.timeline, u.timeline.phonemes[1].key_s), 0.2) << "a";
  EXPECT_EQ(lip_closure_target("m"), 1.0);
  EXPECT_EQ(lip_closure_target("f"), 0.0);
}

TEST(Articulation, TheLipsCloseForALabialAndPartAsFarAsTheirSensorsForA) {
  // The lips' edges move with their sensors (the lips' DFFD controls, docs/deform.md) and the closure rule draws
  // the sensors to contact for b p m: at b's key frame in bā the lips meet along their width (with the edge
  // controls but not the closure rule they stayed 0.94 and 0.64 mm apart halfway to the corners and at the
  // midline), and at ā's the midline gap grows by at least 0.85 of what the sensors part (before the edge
  // controls: 6.6 mm of 9.8).
  const testing::BoundHead& h = bound_heads().front();
  ASSERT_EQ(h.name, "default");
  const auto upper = static_cast<Eigen::Index>(synth::Sensor::upper_lip), lower = static_cast<Eigen::Index>(synth::Sensor::lower_lip);
  const double rest_mid_y = h.head.parts[part_index(h.head, Part::upper_lip)].vertices_mm.col(1).mean();
  const Points& corners = h.binding.parts[part_index(h.head, Part::upper_lip)].controls.rest_mm;  // rows 1, 2: the corners
  const double half_width = 0.5 * std::abs(corners(2, 1) - corners(1, 1));
  HeadFrame rest;
  deform_head(h.head, h.binding, FrameInput{}, rest);
  const HeadFrame b = key_frame(h, "bā");
  for (double y : {rest_mid_y - 0.5 * half_width, rest_mid_y, rest_mid_y + 0.5 * half_width}) {
    std::cout << "[ info ] lip gap at y " << y << ": rest " << lip_gap_mm(h, rest, y) << " mm, b " << lip_gap_mm(h, b, y) << " mm\n";
    EXPECT_LE(lip_gap_mm(h, b, y), 0.3) << "b's lips meet at y = " << y;
  }
  const pipeline::Utterance u = utter("ā", synth::Model::cm, 100.0);
  std::size_t key = 0;
  for (std::size_t f = 0; f < u.trajectories.frame_count(); ++f)
    if (u.trajectories.displacement_mm[f](lower, 2) < u.trajectories.displacement_mm[key](lower, 2)) key = f;
  const synth::Pose& d = u.trajectories.displacement_mm[key];
  HeadFrame a;
  deform_head(h.head, h.binding, frame_inputs(u.trajectories, u.timeline, JawFloor::vowels)[key], a);
  const double sensors = d(upper, 2) - d(lower, 2), opened = lip_gap_mm(h, a, rest_mid_y) - lip_gap_mm(h, rest, rest_mid_y);
  std::cout << "[ info ] a: the lip sensors part by " << sensors << " mm, the lips' midline by " << opened << " mm\n";
  EXPECT_GT(sensors, 8.0) << "the default speaker's /a/ (JD3's LD 9.9 mm)";
  EXPECT_GE(opened, 0.85 * sensors);
}

// How far the rig's incisor point moves vertically (mm, up > 0) when the jaw turns by angle_rad.
double incisor_dz_mm(const JawRig& rig, double angle_rad) {
  return (rig.hinge_mm + axis_rotation(rig.axis, angle_rad) * (rig.incisor_mm - rig.hinge_mm)).z() - rig.incisor_mm.z();
}

TEST(Articulation, JawTurnsSoTheIncisorMovesByItsShareOfTheLowerLip) {
  for (const auto& h : bound_heads()) {
    const JawRig& rig = h.binding.jaw;
    EXPECT_EQ(jaw_angle_rad(rig, 0.0), 0.0);
    for (double dz : {-8.0, -3.0, 1.0}) {
      EXPECT_NEAR(incisor_dz_mm(rig, jaw_angle_rad(rig, dz)), kJawShare * dz, 1e-9) << h.name << " dz " << dz;
    }
    // Closing is limited to kMaxJawRise_mm at the incisor.
    EXPECT_NEAR(incisor_dz_mm(rig, jaw_angle_rad(rig, 10.0)), kMaxJawRise_mm, 1e-9);
    // The vowels' floor opens it further, never less than the lip's share.
    for (auto [dz, floor, drop] : {std::tuple{-3.0, 8.0, -8.0}, std::tuple{-20.0, 2.0, -12.0}, std::tuple{1.0, 4.0, -4.0}}) {
      EXPECT_NEAR(incisor_dz_mm(rig, jaw_angle_rad(rig, dz, floor)), drop, 1e-9) << h.name << " dz " << dz << " floor " << floor;
    }
  }
}

TEST(Articulation, AVowelOpensTheJawAsFarAsJd3sAndARecordingKeepsItsLowerLipsJaw) {
  EXPECT_DOUBLE_EQ(vowel_jaw_drop_mm("a"), 8.6);
  EXPECT_DOUBLE_EQ(vowel_jaw_drop_mm("i"), 4.3);
  EXPECT_EQ(vowel_jaw_drop_mm("z"), 0.0);
  EXPECT_EQ(vowel_jaw_drop_mm("no such phoneme"), 0.0);
  const pipeline::Utterance u = utter("bā", synth::Model::cm, 100.0);
  ASSERT_EQ(u.timeline.phonemes.size(), 2u);
  const double a_key = u.timeline.phonemes[1].key_s;
  const double floor = jaw_floor_mm(u.timeline, a_key);
  std::cout << "[ info ] bā: the jaw's floor at a's key frame " << floor << " mm, at b's "
            << jaw_floor_mm(u.timeline, u.timeline.phonemes[0].key_s) << " mm\n";
  EXPECT_GT(floor, 0.8 * 8.6);
  EXPECT_LE(floor, 8.6);
  std::size_t key = 0;
  while (key + 1 < u.trajectories.frame_count() && u.trajectories.time_s[key + 1] <= a_key) ++key;
  const auto on = frame_inputs(u.trajectories, u.timeline, JawFloor::vowels), off = frame_inputs(u.trajectories, u.timeline, JawFloor::off);
  EXPECT_NEAR(on[key].jaw_floor_mm, jaw_floor_mm(u.timeline, u.trajectories.time_s[key]), 1e-12);
  for (const FrameInput& in : off) EXPECT_EQ(in.jaw_floor_mm, 0.0);
  for (const auto& h : bound_heads()) {
    HeadFrame opened, lip_only;
    deform_head(h.head, h.binding, on[key], opened);
    deform_head(h.head, h.binding, off[key], lip_only);
    const double lip_share = -kJawShare * u.trajectories.displacement_mm[key](static_cast<Eigen::Index>(synth::Sensor::lower_lip), 2);
    const auto drop = [&](double angle) { return -incisor_dz_mm(h.binding.jaw, angle); };
    std::cout << "[ info ] " << h.name << " bā at a's key frame: the incisors drop " << drop(opened.jaw_angle_rad)
              << " mm (the lower lip's share " << drop(lip_only.jaw_angle_rad) << ")\n";
    EXPECT_NEAR(drop(lip_only.jaw_angle_rad), lip_share, 1e-9);
    EXPECT_NEAR(drop(opened.jaw_angle_rad), std::max(lip_share, on[key].jaw_floor_mm), 1e-9);
    EXPECT_GT(drop(opened.jaw_angle_rad), drop(lip_only.jaw_angle_rad) + 1.0);
  }
}

TEST(Articulation, EveryRowOfTheJawTableIsAVowelThatOpensIt) {
  for (const EmbeddedFile& f : default_speaker_files()) {
    if (f.name != "jaw.tsv") continue;
    std::istringstream in{std::string(f.bytes)};
    std::string line;
    int rows = 0;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line.starts_with("phoneme\t")) continue;
      const std::string id = line.substr(0, line.find('\t'));
      EXPECT_TRUE(text::is_vowel(id)) << id;
      EXPECT_GT(vowel_jaw_drop_mm(id), 0.0) << id;
      ++rows;
    }
    EXPECT_EQ(rows, 12);
    return;
  }
  ADD_FAILURE() << "jaw.tsv is not embedded";
}

TEST(Articulation, VelumLowersForNasalsAndRisesForOralPhonemes) {
  const pipeline::Utterance u = utter("mā nǐ", synth::Model::cm, 100.0);
  ASSERT_GE(u.timeline.phonemes.size(), 4u);
  for (const synth::TimedPhoneme& p : u.timeline.phonemes) {
    const double e = velum_elevation(u.timeline, p.key_s);
    if (is_nasal(p.phoneme))
      EXPECT_LT(e, 0.5) << p.phoneme;
    else
      EXPECT_GT(e, 0.5) << p.phoneme;
  }
  EXPECT_LT(velum_elevation(u.timeline, 0.0), 0.25);  // breathing before speech
  for (const auto& h : bound_heads()) {
    const mesh::PartMesh& velum = testing::part_of(h.head, Part::velum);
    Points raised(velum.vertices_mm.rows(), 3);
    bend_velum(h.binding.velum, velum.vertices_mm, 1.0, raised);
    Eigen::Index far = 0;
    (velum.vertices_mm.rowwise() - h.binding.velum.hinge_mm.transpose()).rowwise().squaredNorm().maxCoeff(&far);
    EXPECT_GT(raised(far, 2), velum.vertices_mm(far, 2) + 1.0) << h.name << ": the uvula rises";
  }
}

}  // namespace
}  // namespace fayin::deform
