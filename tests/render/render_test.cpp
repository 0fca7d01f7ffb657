// The renderer draws the head the browser draws: every view shows it, the tongue shows through the translucent
// face from the side, the image is opaque, zi and zhi differ where the tongue tip is, and the contact sheet has
// a cell pair per phoneme segment. Real EGL rendering (Mesa's llvmpipe here); nothing is mocked.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <limits>

#include "render/camera.hpp"
#include "render/png.hpp"
#include "render/posed_head.hpp"
#include "render/sheet.hpp"
#include "render_fixture.hpp"

namespace fayin::render {
namespace {

using testing::count_foreground;
using testing::first_key_time;
using testing::make_clip;
using testing::renderer;

// A pixel of the tongue as the side view shows it, through the 30 % skin and the 30 % jaw: red well above
// green and blue (measured about (185, 133, 132)). The skin alone, the jaw, the teeth, the palate (about
// (199, 170, 167)) and the velum keep red within 30 of green; only the lips are as red, and they are in front of
// the incisors, which the count leaves out.
bool tongue_coloured(const Image& image, int x, int y) {
  const std::size_t o = image.offset(x, y);
  const int r = image.rgba[o], g = image.rgba[o + 1], b = image.rgba[o + 2];
  return r - g > 40 && r - b > 40;
}

// Tongue-coloured pixels behind the upper incisor edge (the head frame's origin) in a side view: anterior is to
// the left there, so behind is to the right of the origin's column.
int count_tongue_behind_incisors(const Image& image) {
  const int x0 = static_cast<int>(project(Camera::side, image.width, image.height, Eigen::Vector3f::Zero()).x()) + 4;
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = std::max(x0, 0); x < image.width; ++x) n += tongue_coloured(image, x, y) ? 1 : 0;
  return n;
}

int count_tongue(const Image& image) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += tongue_coloured(image, x, y) ? 1 : 0;
  return n;
}

TEST(Renderer, EachViewDrawsTheHeadAndTheBothViewIsTheTwoSideBySide) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  const double t = first_key_time(*clip);
  auto front = renderer()->render_frame(*clip, t, View::front, 320, 480);
  auto side = renderer()->render_frame(*clip, t, View::side, 320, 480);
  auto both = renderer()->render_frame(*clip, t, View::both, 640, 480);
  ASSERT_TRUE(front && side && both) << (front ? side ? both.error().message : side.error().message : front.error().message);
  const int area = 320 * 480;
  const int n_front = count_foreground(*front), n_side = count_foreground(*side);
  // The head fills a good part of each view (measured: see the failure message), and neither is nearly all head.
  EXPECT_GT(n_front, area / 5) << n_front;
  EXPECT_GT(n_side, area / 5) << n_side;
  EXPECT_LT(n_front, area * 9 / 10) << n_front;
  EXPECT_LT(n_side, area * 9 / 10) << n_side;
  // Each half of the both view is its view at that size, within 1 % of its foreground pixels.
  const int left = count_foreground(*both, 0, 0, 320, 480), right = count_foreground(*both, 320, 0, 640, 480);
  EXPECT_NEAR(left, n_front, n_front / 100) << "front half";
  EXPECT_NEAR(right, n_side, n_side / 100) << "side half";
  // And the two views differ: the side is not the front again.
  EXPECT_GT(std::abs(n_front - n_side) + std::abs(count_tongue(*front) - count_tongue(*side)), 0);
}

TEST(Renderer, TheTongueShowsThroughTheFaceFromTheSideAndTheImageIsOpaque) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  auto png = renderer()->frame_png(*clip, first_key_time(*clip), View::side, 640, 480);
  ASSERT_TRUE(png) << png.error().message;
  auto side = decode_png(*png);
  ASSERT_TRUE(side) << side.error();
  ASSERT_EQ(side->width, 640);
  ASSERT_EQ(side->height, 480);
  // An opaque face or jaw would hide it (skin and jaw colours are far from red).
  const int tongue = count_tongue_behind_incisors(*side);
  EXPECT_GT(tongue, 3000) << "tongue-coloured pixels behind the incisors in the side view";
  // The alpha channel of every pixel is 255: the translucent face blended over the opaque background leaves it
  // opaque (glBlendFuncSeparate).
  int not_opaque = 0;
  for (std::size_t i = 3; i < side->rgba.size(); i += 4) not_opaque += side->rgba[i] == 255 ? 0 : 1;
  EXPECT_EQ(not_opaque, 0);
}

// From the front the tongue shows through the mouth's opening, not through the chin: the jaw hides the tongue's
// underside (part_style.hpp, occludes). At rest, below the closed lips (z -18 ... -45 mm, |y| <= 20 mm: the chin,
// in front of the jaw's symphysis) no pixel is the tongue's red (before the jaw occluded, 1,145 such pixels: the tongue's
// front as a peg through the chin); at /a/ the open mouth shows more of the tongue than at rest.
TEST(Renderer, FromTheFrontTheTongueShowsThroughTheMouthNotThroughTheChin) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("ba1");
  ASSERT_TRUE(clip);
  const auto at = [](float y, float z) { return project(Camera::front, 640, 480, Eigen::Vector3f(0.0f, y, z)); };
  const Eigen::Vector2f top_left = at(-20.0f, -18.0f), bottom_right = at(20.0f, -45.0f);
  const int x0 = static_cast<int>(std::min(top_left.x(), bottom_right.x())),
            x1 = static_cast<int>(std::max(top_left.x(), bottom_right.x()));
  const int y0 = static_cast<int>(std::min(top_left.y(), bottom_right.y())),
            y1 = static_cast<int>(std::max(top_left.y(), bottom_right.y()));
  ASSERT_LT(x0, x1);
  ASSERT_LT(y0, y1);
  auto rest = renderer()->render_frame(*clip, 0.0, View::front, 640, 480);
  auto open = renderer()->render_frame(*clip, clip->timeline.phonemes.at(1).key_s, View::front, 640, 480);
  ASSERT_TRUE(rest && open) << (rest ? open.error().message : rest.error().message);
  int chin = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) chin += tongue_coloured(*rest, x, y) ? 1 : 0;
  std::cout << "[ info ] at rest " << chin << " tongue-coloured pixels below the lips, " << count_tongue(*rest) << " in the view; at /a/ "
            << count_tongue(*open) << "\n";
  EXPECT_EQ(chin, 0);
  EXPECT_GT(count_tongue(*open), count_tongue(*rest) + 50) << "the open mouth shows the tongue";
}

TEST(Renderer, ZiAndZhiDifferInTheMouthAndOneTextAlwaysRendersTheSame) {
  FAYIN_REQUIRE_EGL();
  auto zi = make_clip("zi1");
  auto zhi = make_clip("zhi1");
  auto zi_again = make_clip("zi1");
  ASSERT_TRUE(zi && zhi && zi_again);
  constexpr int w = 640, h = 480;
  // At the key frame of the initial (z, zh): the tongue tip behind the teeth or curled back to the palate.
  auto a = renderer()->render_frame(*zi, first_key_time(*zi), View::side, w, h);
  auto b = renderer()->render_frame(*zhi, first_key_time(*zhi), View::side, w, h);
  auto a2 = renderer()->render_frame(*zi_again, first_key_time(*zi_again), View::side, w, h);
  ASSERT_TRUE(a && b && a2);
  EXPECT_EQ(a->rgba, a2->rgba) << "the same text rendered twice";

  // The mouth: a box from 20 mm behind the rest tongue tip to 40 mm in front of it (the lips, which zh protrudes
  // more than z), 30 mm high, projected into the side view.
  const mesh::Head& head = zi->head->head;
  const auto tip = std::ranges::find(head.landmarks, synth::Sensor::tongue_tip, &mesh::Landmark::sensor);
  ASSERT_NE(tip, head.landmarks.end());
  const mesh::PartMesh* tongue = head.find(tip->part);
  ASSERT_NE(tongue, nullptr);
  const Eigen::Vector3f p = tongue->vertices_mm.row(tip->vertex).transpose().cast<float>();
  const Eigen::Vector2f lo = project(Camera::side, w, h, p + Eigen::Vector3f(-20, 0, 15));
  const Eigen::Vector2f hi = project(Camera::side, w, h, p + Eigen::Vector3f(40, 0, -15));
  const int x0 = std::clamp(int(std::min(lo.x(), hi.x())), 0, w), x1 = std::clamp(int(std::max(lo.x(), hi.x())), 0, w);
  const int y0 = std::clamp(int(std::min(lo.y(), hi.y())), 0, h), y1 = std::clamp(int(std::max(lo.y(), hi.y())), 0, h);
  ASSERT_GT((x1 - x0) * (y1 - y0), 1000) << "the mouth box is on screen";
  int inside = 0, outside = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t o = a->offset(x, y);
      bool differs = false;
      for (int c = 0; c < 3; ++c) differs |= std::abs(int(a->rgba[o + c]) - int(b->rgba[o + c])) > 16;
      if (!differs) continue;
      (x >= x0 && x < x1 && y >= y0 && y < y1 ? inside : outside) += 1;
    }
  EXPECT_GT(inside, 300) << "pixels that differ between zi and zhi in the mouth";
  // Most of what differs is there: the rest of the head (the jaw's skin, the cheeks) moves less between the two.
  EXPECT_GT(inside, outside) << "inside " << inside << ", outside " << outside;
}

TEST(Renderer, TheContactSheetHasALabelledColumnPerPhonemeSegmentWithAPanelPerView) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zhi1 zi1 a1");
  ASSERT_TRUE(clip);
  const std::size_t segments = clip->timeline.phonemes.size();
  ASSERT_GE(segments, 5u);  // zh, i, z, i, a
  const std::vector<View> views = {View::front, View::side};
  const SheetLayout layout = sheet_layout(*clip, views);
  ASSERT_EQ(layout.cells.size(), segments);
  auto sheet = renderer()->render_sheet(*clip, views);
  ASSERT_TRUE(sheet) << sheet.error().message;
  EXPECT_EQ(sheet->width, layout.width);
  EXPECT_EQ(sheet->height, layout.height);
  EXPECT_EQ(layout.width, kSheetGutterPx + int(segments) * (kSheetCellWidth + kSheetGutterPx));
  EXPECT_EQ(layout.height, kSheetGutterPx + kSheetLabelHeight + 2 * (kSheetCellHeight + kSheetGutterPx));
  const int cell_area = kSheetCellWidth * kSheetCellHeight;
  for (const SheetCell& cell : layout.cells) {
    EXPECT_EQ(cell.frame, frame_at(*clip, clip->timeline.phonemes[cell.segment].key_s));
    const int x = layout.cell_x(cell);
    for (std::size_t k = 0; k < views.size(); ++k) {
      const int y = layout.panel_y(cell, k);
      const int panel = count_foreground(*sheet, x, y, x + kSheetCellWidth, y + kSheetCellHeight);
      EXPECT_GT(panel, cell_area / 5) << view_name(views[k]) << " panel of segment " << cell.segment;
      // The panel is the frame's render at the panel's size.
      auto alone =
          renderer()->render_frame(*clip, clip->timeline.phonemes[cell.segment].key_s, views[k], kSheetCellWidth, kSheetCellHeight);
      ASSERT_TRUE(alone);
      EXPECT_EQ(count_foreground(*alone), panel) << view_name(views[k]) << ", segment " << cell.segment;
    }
  }
  // The gutter between the first two columns is the gutter colour from top to bottom.
  for (int y = 0; y < sheet->height; ++y) {
    const std::size_t o = sheet->offset(kSheetGutterPx + kSheetCellWidth, y);
    ASSERT_TRUE(std::equal(kSheetGutterRgba.begin(), kSheetGutterRgba.end(), sheet->rgba.begin() + long(o))) << y;
  }
}

TEST(Renderer, RejectsTimesOutsideTheClipAndSizesOutsideTheLimits) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  const double d = clip->timeline.duration_s;
  for (double t : {-0.01, d + 0.01, std::numeric_limits<double>::quiet_NaN()}) {
    auto r = renderer()->render_frame(*clip, t, View::front, 64, 64);
    ASSERT_FALSE(r) << t;
    EXPECT_EQ(r.error().kind, RenderError::Kind::bad_request);
    EXPECT_NE(r.error().message.find("t: "), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(fmt::format("{} s", d)), std::string::npos) << r.error().message;
  }
  for (auto [w, h] : {std::pair{15, 64}, std::pair{64, 2049}, std::pair{0, 0}}) {
    auto r = renderer()->render_frame(*clip, 0.0, View::front, w, h);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind, RenderError::Kind::bad_request);
  }
  // The ends of the clip are fine: 0 is the first frame, the duration the last.
  EXPECT_TRUE(renderer()->render_frame(*clip, 0.0, View::front, 16, 16));
  EXPECT_TRUE(renderer()->render_frame(*clip, d, View::front, 16, 16));
  EXPECT_EQ(frame_at(*clip, d), clip->frames.size() - 1);
}

TEST(RenderViews, ParseAndNameRoundTrip) {
  for (View v : {View::front, View::side, View::mid, View::both}) EXPECT_EQ(parse_view(view_name(v)), v);
  EXPECT_EQ(parse_view("mid"), View::mid);
  EXPECT_FALSE(parse_view("top"));
  EXPECT_FALSE(parse_view("Front"));
}

}  // namespace
}  // namespace fayin::render
