// The midsagittal cutaway: the cut's geometry (contours, the face's hole, the airway) on plain meshes, and the mid
// view as drawn: the tongue, palate and incisors cut and capped in their colours, the cut faces solid (no hole
// through the tongue's cut), air where the vocal tract is and flesh around it, zi and zhi told apart at the
// tongue tip. Real EGL rendering (Mesa's llvmpipe here); nothing is mocked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "deform/palate_contact.hpp"
#include "render/airway.hpp"
#include "render/camera.hpp"
#include "render/cut_contour.hpp"
#include "render/part_style.hpp"
#include "render/posed_head.hpp"
#include "render/sheet.hpp"
#include "render_fixture.hpp"
#include "stream/head_model.hpp"

namespace fayin::render {
namespace {

using testing::first_key_frame;
using testing::first_key_time;
using testing::is_background;
using testing::make_clip;
using testing::renderer;

// A unit cube [0, 1]^3 with outward (counter-clockwise) triangles, 8 vertices.
std::vector<float> cube_positions() {
  std::vector<float> p;
  for (int i = 0; i < 8; ++i) p.insert(p.end(), {float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
  return p;
}
mesh::Triangles cube_triangles() {
  mesh::Triangles t(12, 3);
  t << 0, 2, 1, 1, 2, 3,  // z = 0
      4, 5, 6, 5, 7, 6,   // z = 1
      0, 1, 4, 1, 5, 4,   // y = 0
      2, 6, 3, 3, 6, 7,   // y = 1
      0, 4, 2, 2, 4, 6,   // x = 0
      1, 3, 5, 3, 7, 5;   // x = 1
  return t;
}

TEST(RenderCutContour, APlaneThroughACubeCutsItsSquareOnce) {
  const std::vector<CutSegment> segments = cut_segments(cube_positions(), cube_triangles(), 0.5f);
  // The four side faces' eight triangles each cross y = 0.5 once; the faces at y = 0 and y = 1 do not.
  ASSERT_EQ(segments.size(), 8u);
  float length = 0.0f;
  for (const CutSegment& s : segments) {
    length += (s.b_mm - s.a_mm).norm();
    for (const Eigen::Vector2f& e : {s.a_mm, s.b_mm}) {
      const bool on_square =
          std::abs(e.x()) < 1e-6f || std::abs(e.x() - 1) < 1e-6f || std::abs(e.y()) < 1e-6f || std::abs(e.y() - 1) < 1e-6f;
      EXPECT_TRUE(on_square) << e.transpose();
    }
  }
  EXPECT_NEAR(length, 4.0f, 1e-5f) << "the perimeter of the unit square";
  EXPECT_TRUE(cut_segments(cube_positions(), cube_triangles(), 1.5f).empty()) << "a plane that misses the cube";
}

TEST(RenderCutContour, AClosedMeshHasNoHoleAndAnOpenOneIsClosedByItsFan) {
  EXPECT_TRUE(boundary_loops(cube_triangles()).empty());
  // Without its top face (z = 1) the cube has one hole, the top square's four edges.
  const mesh::Triangles all = cube_triangles();
  mesh::Triangles open(10, 3);
  open << all.topRows(2), all.bottomRows(8);
  const auto loops = boundary_loops(open);
  ASSERT_EQ(loops.size(), 1u);
  std::vector<int> hole = loops[0];
  std::ranges::sort(hole);
  EXPECT_EQ(hole, (std::vector<int>{4, 5, 6, 7}));
  const mesh::Triangles fan = hole_fans(loops, 8);
  ASSERT_EQ(fan.rows(), 4);
  mesh::Triangles closed(open.rows() + fan.rows(), 3);
  closed << open, fan;
  EXPECT_TRUE(boundary_loops(closed).empty()) << "the fan closes the hole, consistently oriented";
  const std::vector<float> centroid = loop_centroids(cube_positions(), loops);
  ASSERT_EQ(centroid.size(), 3u);
  EXPECT_FLOAT_EQ(centroid[0], 0.5f);
  EXPECT_FLOAT_EQ(centroid[1], 0.5f);
  EXPECT_FLOAT_EQ(centroid[2], 1.0f);
}

bool segments_cross(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c, const Eigen::Vector2f& d) {
  const auto orient = [](const Eigen::Vector2f& p, const Eigen::Vector2f& q, const Eigen::Vector2f& r) {
    return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
  };
  return orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0;
}

bool inside(const std::vector<Eigen::Vector2f>& polygon, float x, float z) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2f &a = polygon[i], &b = polygon[j];
    if ((a.y() > z) != (b.y() > z) && x < a.x() + (z - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) in = !in;
  }
  return in;
}

TEST(RenderAirway, IsASimplePolygonAtEveryJawAngleAndHoldsTheVocalTractNotTheTissue) {
  const Eigen::Vector3d hinge(-75, 0, 25), axis = Eigen::Vector3d::UnitY();
  // From the jaw's closest (1 mm beyond rest at the incisors) to its widest opening (20 mm): deform/jaw.hpp.
  for (double angle : {-0.0125, 0.0, 0.1, 0.25}) {
    const std::vector<Eigen::Vector2f> outline = airway_outline_mm(angle, hinge, axis);
    const std::size_t n = outline.size();
    ASSERT_GE(n, 4u);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;  // neighbours through the closing edge
        EXPECT_FALSE(segments_cross(outline[i], outline[(i + 1) % n], outline[j], outline[(j + 1) % n]))
            << "edges " << i << " and " << j << " cross at jaw angle " << angle;
      }
  }
  const std::vector<Eigen::Vector2f> rest = airway_outline_mm(0.0, hinge, axis);
  // Air: between tongue and palate, between the lips, in the nasal cavity, behind the uvula, in the pharynx.
  const std::vector<Eigen::Vector2f> air = {{-25, 14}, {7, -2}, {-30, 28}, {-70, -5}, {-70, -35}};
  for (const Eigen::Vector2f& p : air) EXPECT_TRUE(inside(rest, p.x(), p.y())) << p.transpose();
  // Tissue: the chin, the forehead behind the nose, the back of the neck, under the tongue.
  const std::vector<Eigen::Vector2f> tissue = {{6, -30}, {-30, 50}, {-88, 0}, {-30, -38}};
  for (const Eigen::Vector2f& p : tissue) EXPECT_FALSE(inside(rest, p.x(), p.y())) << p.transpose();
  // The front of the floor rides on the jaw: open, the point behind the lower incisors is lower.
  const std::vector<Eigen::Vector2f> open = airway_outline_mm(0.25, hinge, axis);
  float lowest_rest = 0, lowest_open = 0;
  for (std::size_t i = 0; i < rest.size(); ++i)
    if (rest[i].x() > -12.0f && rest[i].y() < -10.0f) {
      lowest_rest = std::min(lowest_rest, rest[i].y());
      lowest_open = std::min(lowest_open, open[i].y());
    }
  EXPECT_LT(lowest_open, lowest_rest - 10.0f);
}

TEST(RenderCutawayHead, EveryPartOfTheDefaultHeadIsClosedButTheFaceWhoseOneHoleIsTheMouth) {
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  for (const mesh::PartMesh& m : clip->head->head.parts) {
    const auto loops = boundary_loops(m.triangles);
    if (m.part != mesh::Part::face) {
      EXPECT_TRUE(loops.empty()) << mesh::part_infos()[std::size_t(m.part)].name << " has " << loops.size() << " holes";
      continue;
    }
    ASSERT_EQ(loops.size(), 1u) << "the face's holes";
    // The mouth: its loop surrounds the lips' midline, in front of the teeth.
    float x_min = 1e9f, z_min = 1e9f, z_max = -1e9f;
    for (int v : loops[0]) {
      x_min = std::min(x_min, float(m.vertices_mm(v, 0)));
      z_min = std::min(z_min, float(m.vertices_mm(v, 2)));
      z_max = std::max(z_max, float(m.vertices_mm(v, 2)));
    }
    EXPECT_GT(x_min, -10.0f);
    EXPECT_LT(z_min, -2.0f);
    EXPECT_GT(z_max, -2.0f);
  }
}

// A pixel of a cap's flat colour (the cap's inside; its antialiased edges blend with what borders it).
bool cap_coloured(const Image& image, int x, int y, mesh::Part part, int tol = 3) {
  const std::array<std::uint8_t, 3> c = section_style(part).cap_srgb;
  const std::size_t o = image.offset(x, y);
  for (std::size_t k = 0; k < 3; ++k)
    if (std::abs(int(image.rgba[o + k]) - int(c[k])) > tol) return false;
  return true;
}

struct Box {
  int x0, y0, x1, y1;
};

// The pixels of the mid view that show the rectangle [x0, x1] x [z0, z1] (mm) of the cut plane.
Box plane_box(int w, int h, float x0, float x1, float z0, float z1) {
  const Eigen::Vector2f a = project(Camera::mid, w, h, {x0, 0, z0}), b = project(Camera::mid, w, h, {x1, 0, z1});
  return {std::clamp(int(std::min(a.x(), b.x())), 0, w), std::clamp(int(std::min(a.y(), b.y())), 0, h),
          std::clamp(int(std::max(a.x(), b.x())), 0, w), std::clamp(int(std::max(a.y(), b.y())), 0, h)};
}

int count_part(const Image& image, const Box& box, mesh::Part part) {
  int n = 0;
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x) n += cap_coloured(image, x, y, part) ? 1 : 0;
  return n;
}

TEST(RenderCutaway, TheMidViewCapsTheTongueThePalateAndTheIncisorsInsideTheMouth) {
  FAYIN_REQUIRE_EGL();
  constexpr int w = 640, h = 480;
  auto mid = first_key_frame("zi1", View::mid);
  ASSERT_TRUE(mid);
  // The mouth: from the lips to the pharynx, from under the tongue to above the palate.
  const Box mouth = plane_box(w, h, -65, 15, -40, 25);
  ASSERT_GT((mouth.x1 - mouth.x0) * (mouth.y1 - mouth.y0), 50000);
  // At 4.8 pixels a mm the tongue's section (about 1,100 mm^2) is some 25,000 pixels, the palate's 3,500, an upper
  // incisor's 300 (measured: see the failure message).
  const int tongue = count_part(*mid, mouth, mesh::Part::tongue);
  const int palate = count_part(*mid, mouth, mesh::Part::hard_palate);
  const int incisor = count_part(*mid, mouth, mesh::Part::upper_teeth);
  const int lips = count_part(*mid, mouth, mesh::Part::upper_lip) + count_part(*mid, mouth, mesh::Part::lower_lip);
  const int velum = count_part(*mid, mouth, mesh::Part::velum);
  EXPECT_GT(tongue, 10000) << "tongue-coloured pixels in the mouth";
  EXPECT_GT(palate, 1000) << "palate-coloured pixels in the mouth";
  EXPECT_GT(incisor, 100) << "upper-incisor-coloured pixels in the mouth";
  EXPECT_GT(lips, 2000) << "lip-coloured pixels";
  EXPECT_GT(velum, 1000) << "velum-coloured pixels";
  // Every part opaque: no pixel of the PNG has alpha < 255.
  int not_opaque = 0;
  for (std::size_t i = 3; i < mid->rgba.size(); i += 4) not_opaque += mid->rgba[i] == 255 ? 0 : 1;
  EXPECT_EQ(not_opaque, 0);
}

TEST(RenderCutaway, TheTonguesCutIsSolidFromItsFrontToItsBackEdge) {
  FAYIN_REQUIRE_EGL();
  constexpr int w = 640, h = 480;
  auto mid = first_key_frame("zi1", View::mid);
  ASSERT_TRUE(mid);
  // Rows through the tongue's body, well inside its rest outline (z -32 to +2).
  for (const float z_mm : {-20.0f, -12.0f, -5.0f}) {
    const int row = int(project(Camera::mid, w, h, {-30, 0, z_mm}).y());
    int first = -1, last = -1;
    for (int x = 0; x < w; ++x)
      if (cap_coloured(*mid, x, row, mesh::Part::tongue)) {
        if (first < 0) first = x;
        last = x;
      }
    ASSERT_GE(first, 0) << "no tongue on the row at z = " << z_mm;
    EXPECT_GT(last - first, 100) << "the tongue's width on the row at z = " << z_mm;
    int background = 0, tongue = 0;
    for (int x = first; x <= last; ++x) {
      background += is_background(*mid, x, row) ? 1 : 0;
      tongue += cap_coloured(*mid, x, row, mesh::Part::tongue) ? 1 : 0;
    }
    // Uncapped, the cut would show the background (or the flesh) through the tongue's open half.
    EXPECT_EQ(background, 0) << "background pixels inside the tongue's cut at z = " << z_mm;
    EXPECT_GT(tongue, (last - first + 1) * 95 / 100) << "z = " << z_mm;
  }
}

TEST(RenderCutaway, TheVocalTractIsAirAndTheHeadAroundItFlesh) {
  FAYIN_REQUIRE_EGL();
  constexpr int w = 640, h = 480;
  auto mid = first_key_frame("zi1", View::mid);
  ASSERT_TRUE(mid);
  const auto pixel = [&](const Eigen::Vector2f& xz) { return project(Camera::mid, w, h, {xz.x(), 0, xz.y()}).cast<int>().eval(); };
  // Air (the background colour): above the tongue under the palate (in l, whose sides drop: zi's are braced
  // against the palate's margins and show there, below), in the nasal cavity, in the pharynx, and in front of the
  // face.
  const std::vector<Eigen::Vector2f> air = {{-30, 28}, {-72, -30}, {30, -5}};
  auto l = first_key_frame("le1", View::mid);
  ASSERT_TRUE(l);
  EXPECT_TRUE(is_background(*l, pixel({-25, 14}).x(), pixel({-25, 14}).y()));
  for (const Eigen::Vector2f& p : air) EXPECT_TRUE(is_background(*mid, pixel(p).x(), pixel(p).y())) << p.transpose() << " mm";
  // Flesh (the face's cap): the chin in front of the jaw, above the nasal cavity, behind the pharynx wall.
  const std::vector<Eigen::Vector2f> flesh = {{6, -32}, {-30, 44}, {-88, 10}};
  for (const Eigen::Vector2f& p : flesh)
    EXPECT_TRUE(cap_coloured(*mid, pixel(p).x(), pixel(p).y(), mesh::Part::face)) << p.transpose() << " mm";
}

// A pixel of the tongue's sides seen through the cut.
bool side_coloured(const Image& image, int x, int y, int tol = 3) {
  const std::array<std::uint8_t, 3> c = tongue_side_srgb();
  const std::size_t o = image.offset(x, y);
  for (std::size_t k = 0; k < 3; ++k)
    if (std::abs(int(image.rgba[o + k]) - int(c[k])) > tol) return false;
  return true;
}

TEST(RenderCutaway, NsSidesShowAboveTheSectionAndLsDoNot) {
  // n seals the tongue's sides against the palate's margins, l lowers them (deform/tongue_sides.hpp): above the
  // tongue's section, in the air under the palate, n's sides show in their pale tint and l's do not.
  FAYIN_REQUIRE_EGL();
  constexpr int w = 640, h = 480;
  auto n = first_key_frame("nē", View::mid);
  auto l = first_key_frame("lē", View::mid);
  ASSERT_TRUE(n && l);
  const Box above = plane_box(w, h, -35, -15, 10, 18);
  int n_side = 0, l_side = 0, pixels = 0;
  for (int y = above.y0; y < above.y1; ++y)
    for (int x = above.x0; x < above.x1; ++x) {
      n_side += side_coloured(*n, x, y) ? 1 : 0;
      l_side += side_coloured(*l, x, y) ? 1 : 0;
      ++pixels;
    }
  std::cout << "[ info ] side-tinted pixels between x -35 and -15 mm, z 10 and 18 mm: n " << n_side << ", l " << l_side << " of " << pixels
            << "\n";
  EXPECT_GT(n_side, pixels / 2);
  EXPECT_EQ(l_side, 0);
}

TEST(RenderCutaway, ZiAndZhiDifferAroundTheTongueTipAndOneTextAlwaysDrawsTheSame) {
  FAYIN_REQUIRE_EGL();
  constexpr int w = 640, h = 480;
  auto a = first_key_frame("zī", View::mid);
  auto b = first_key_frame("zhī", View::mid);
  auto a2 = first_key_frame("zī", View::mid);
  ASSERT_TRUE(a && b && a2);
  EXPECT_EQ(a->rgba, a2->rgba) << "the same text drawn twice";
  // Where they differ: the whole tongue (its front most of all: the tip against the upper incisors for z, drawn back
  // for zh), the lips (zh's protrusion) and a pixel's shift of the skin's outline around them.
  const Box mouth = plane_box(w, h, -65, 15, -40, 25);
  const Box front = plane_box(w, h, -35, 5, -15, 20);
  int in_mouth = 0, elsewhere = 0, at_front = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t o = a->offset(x, y);
      bool differs = false;
      for (std::size_t c = 0; c < 3; ++c) differs |= std::abs(int(a->rgba[o + c]) - int(b->rgba[o + c])) > 16;
      if (!differs) continue;
      const auto in = [&](const Box& r) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; };
      (in(mouth) ? in_mouth : elsewhere) += 1;
      at_front += in(front) ? 1 : 0;
    }
  EXPECT_GT(at_front, 1000) << "pixels that differ between zi and zhi at the front of the mouth (measured 3,345)";
  EXPECT_GT(in_mouth, 4 * elsewhere) << "in the mouth " << in_mouth << ", elsewhere " << elsewhere;
}

bool near_colour(const Image& image, int x, int y, const std::array<int, 3>& srgb, int tol = 12) {
  const std::size_t o = image.offset(x, y);
  for (std::size_t c = 0; c < 3; ++c)
    if (std::abs(int(image.rgba[o + c]) - srgb[c]) > tol) return false;
  return true;
}

constexpr std::array<int, 3> kContactOn = {0xc0, 0x39, 0x2b};  // renderer.cpp kContactOnSrgb
constexpr std::array<int, 3> kContactOff = {0xf4, 0xec, 0xd8};

// The rows whose two middle electrodes have one touched, at a frame.
std::vector<int> midline_rows_touched(const stream::Clip& clip, std::size_t frame) {
  const auto& electrodes = clip.head->binding.epg.electrodes;
  const std::uint64_t on = clip.palate_contacts.at(frame);
  std::vector<int> rows;
  for (std::size_t i = 0; i < electrodes.size(); ++i) {
    const int middle = deform::epg_row_size(electrodes[i].row) / 2;
    if (electrodes[i].column == middle && (((on >> i) & 1) != 0 || ((on >> (i - 1)) & 1) != 0)) rows.push_back(electrodes[i].row);
  }
  return rows;
}

TEST(RenderCutaway, ThePalatesCutShowsEachEpgRowsMiddleTouchedOrNotZAtTheFrontZhBehindIt) {
  FAYIN_REQUIRE_EGL();
  auto zi = make_clip("zī");
  auto zhi = make_clip("zhī");
  ASSERT_TRUE(zi && zhi);
  constexpr int w = 640, h = 480;
  std::vector<std::vector<int>> touched;
  for (const auto& clip : {zi, zhi}) {
    const std::size_t frame = frame_at(*clip, first_key_time(*clip));
    auto mid = renderer()->render_frame(*clip, first_key_time(*clip), View::mid, w, h);
    ASSERT_TRUE(mid) << mid.error().message;
    const auto& electrodes = clip->head->binding.epg.electrodes;
    ASSERT_EQ(electrodes.size(), std::size_t(deform::kEpgElectrodes));
    touched.push_back(midline_rows_touched(*clip, frame));
    // Each row's disc sits midway between its two middle electrodes, on the palate's (or the incisors') cut.
    for (std::size_t i = 0; i < electrodes.size(); ++i) {
      const int middle = deform::epg_row_size(electrodes[i].row) / 2;
      if (electrodes[i].column != middle) continue;
      const Eigen::Vector3d at = (electrodes[i].position_mm + electrodes[i - 1].position_mm) / 2;
      const Eigen::Vector2f px = project(Camera::mid, w, h, {float(at.x()), 0, float(at.z())});
      const bool lit = std::ranges::find(touched.back(), electrodes[i].row) != touched.back().end();
      EXPECT_TRUE(near_colour(*mid, int(px.x()), int(px.y()), lit ? kContactOn : kContactOff))
          << clip->text << " row " << electrodes[i].row << (lit ? " touched" : " untouched") << " at pixel " << px.transpose();
    }
  }
  ASSERT_FALSE(touched[0].empty()) << "z touches the palate's midline";
  ASSERT_FALSE(touched[1].empty()) << "zh touches the palate's midline";
  EXPECT_LT(touched[0].back(), touched[1].front()) << "z's contact in front of zh's";
}

TEST(RenderSheet, EachMidPanelHasTheContactGridLitAsItsFramesContacts) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zī zhī");
  ASSERT_TRUE(clip);
  auto sheet = renderer()->render_sheet(*clip);
  ASSERT_TRUE(sheet) << sheet.error().message;
  const SheetLayout layout = sheet_layout(*clip);
  int lit_panels = 0;
  for (const SheetCell& cell : layout.cells) {
    // The grid: the panel's top right corner, some 56 x 56 pixels.
    const int x0 = layout.cell_x(cell) + kSheetCellWidth - 64, y0 = layout.panel_y(cell, 0);
    int red = 0;
    for (int y = y0; y < y0 + 64; ++y)
      for (int x = x0; x < x0 + 64; ++x) red += near_colour(*sheet, x, y, kContactOn, 24) ? 1 : 0;
    const int on = deform::contact_count(clip->palate_contacts.at(cell.frame));
    lit_panels += on > 0 ? 1 : 0;
    // A lit electrode is a disc of radius 1.5 px inside its rim: about 7 pixels.
    EXPECT_GE(red, 4 * on) << "segment " << cell.segment << ": " << on << " electrodes touched, " << red << " red pixels";
    EXPECT_LE(red, 12 * on) << "segment " << cell.segment << ": " << on << " electrodes touched, " << red << " red pixels";
  }
  EXPECT_GE(lit_panels, 2) << "z's and zh's key frames both touch the palate";
}

}  // namespace
}  // namespace fayin::render
