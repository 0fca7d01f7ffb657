// The contact sheet's labels: the text of each column (tone-marked pinyin, tests/text/tone_marks_test.cpp; the phoneme, the key time), the
// font that draws it (FreeType, WenQuanYi Micro Hei), the sheet's label strip and its panels (mid by default), and the list of panel views
// a sheet takes. A machine without the font draws the sheet without labels.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "render/label_font.hpp"
#include "render/sheet.hpp"
#include "render/sheet_label.hpp"
#include "render_fixture.hpp"

namespace fayin::render {
namespace {

using testing::count_foreground;
using testing::make_clip;
using testing::renderer;

TEST(RenderSheetLabel, NamesTheSyllableThePhonemeAndTheKeyTime) {
  auto pinyin = make_clip("zhī");
  auto hanzi = make_clip("知");
  ASSERT_TRUE(pinyin && hanzi);
  ASSERT_GE(pinyin->timeline.phonemes.size(), 2u);
  const synth::TimedPhoneme& zh = pinyin->timeline.phonemes[0];
  EXPECT_EQ(zh.phoneme, "zh");
  EXPECT_EQ(sheet_label(*pinyin, 0), fmt::format("zhī · zh · {:.2f} s", zh.key_s));
  const synth::TimedPhoneme& i = pinyin->timeline.phonemes[1];
  EXPECT_EQ(i.phoneme, "iii");
  EXPECT_EQ(sheet_label(*pinyin, 1), fmt::format("zhī · -i [ʅ] · {:.2f} s", i.key_s)) << "what a teacher reads, not the id";
  auto zi = make_clip("zī");
  ASSERT_TRUE(zi);
  ASSERT_GE(zi->timeline.phonemes.size(), 2u);
  EXPECT_EQ(sheet_label(*zi, 1), fmt::format("zī · -i [ɿ] · {:.2f} s", zi->timeline.phonemes[1].key_s));
  // Written in Hanzi: the character, then its reading.
  EXPECT_EQ(sheet_label(*hanzi, 0).rfind("知 zhī · zh · ", 0), 0u) << sheet_label(*hanzi, 0);
}

// The views of a list, or none when it is refused.
std::vector<View> views_of(std::string_view list) {
  auto views = parse_sheet_views(list);
  return views ? *views : std::vector<View>{};
}

TEST(RenderSheetViews, ParseOneToThreeOfFrontSideAndMidEachOnce) {
  EXPECT_EQ(views_of("mid"), (std::vector<View>{View::mid}));
  EXPECT_EQ(views_of("mid,front"), (std::vector<View>{View::mid, View::front}));
  EXPECT_EQ(views_of("front,side,mid"), (std::vector<View>{View::front, View::side, View::mid}));
  for (const char* bad : {"", "top", "mid,", "both", "mid,mid", "front,side,mid,front", "Mid"}) {
    const auto r = parse_sheet_views(bad);
    EXPECT_FALSE(r) << "'" << bad << "'";
  }
  EXPECT_NE(parse_sheet_views("top").error().find("'top' is not one of front, side, mid"), std::string::npos);
}

TEST(RenderLabelFont, AMissingOrBrokenFontIsAnErrorNamingTheFile) {
  const auto missing = LabelFont::open("/nonexistent/font.ttf", 14);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("/nonexistent/font.ttf"), std::string::npos) << missing.error();
  const std::filesystem::path junk = std::filesystem::path(::testing::TempDir()) / "fayin_not_a_font.ttf";
  std::ofstream(junk) << "not a font at all";
  const auto broken = LabelFont::open(junk.string(), 14);
  ASSERT_FALSE(broken);
  EXPECT_NE(broken.error().find("fayin_not_a_font.ttf"), std::string::npos) << broken.error();
  std::filesystem::remove(junk);
}

// A font for the text tests; they skip on a machine without the default font, which the [run] packages install.
std::unique_ptr<LabelFont> default_font() {
  auto font = LabelFont::open(kLabelFontPath, kSheetLabelPixelHeight);
  return font ? std::move(*font) : nullptr;
}

int count_not(const Image& image, const std::array<std::uint8_t, 4>& colour, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      n += std::equal(colour.begin(), colour.begin() + 3, image.rgba.begin() + long(image.offset(x, y))) ? 0 : 1;
  return n;
}

TEST(RenderLabelFont, DrawsPinyinAndHanziInsideItsClipAndNowhereElse) {
  auto font = default_font();
  if (!font) GTEST_SKIP() << kLabelFontPath << " is not installed (Debian fonts-wqy-microhei)";
  constexpr std::array<std::uint8_t, 4> white = {255, 255, 255, 255};
  for (const std::string text : {"zhī · zh · 0.15 s", "知吃", "ǖǘǚǜ"}) {
    Image image{200, 40, {}};
    image.rgba.resize(image.offset(0, 40));
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) std::memcpy(&image.rgba[i], white.data(), 4);
    EXPECT_GT(font->width(text), 10) << text;
    font->draw(image, text, 10, 25, {0, 0, 0}, {5, 5, 150, 35});
    EXPECT_GT(count_not(image, white, 5, 5, 150, 35), 30) << text << ": pixels drawn inside the clip";
    EXPECT_EQ(count_not(image, white, 0, 0, 200, 5) + count_not(image, white, 0, 35, 200, 40) + count_not(image, white, 0, 0, 5, 40) +
                  count_not(image, white, 150, 0, 200, 40),
              0)
        << text << ": pixels drawn outside the clip";
  }
  EXPECT_GT(font->ascender_px(), 8);
}

// The ink of one string drawn alone, and where: the rows it reaches.
struct Ink {
  int pixels = 0, top = 1000, bottom = -1;
};
Ink ink_of(LabelFont& font, const std::string& text) {
  Image image{60, 40, std::vector<std::uint8_t>(60 * 40 * 4, 255)};
  font.draw(image, text, 10, 28, {0, 0, 0}, {0, 0, 60, 40});
  Ink ink;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x)
      if (image.rgba[image.offset(x, y)] < 200) {
        ++ink.pixels;
        ink.top = std::min(ink.top, y);
        ink.bottom = std::max(ink.bottom, y);
      }
  return ink;
}

// -i [ʅ] and -i [ɿ]: the label font has no ʅ ɿ; the fallback (DejaVu Sans) draws them, each its own picture, with as
// much ink as a letter, not the missing-glyph box (drawn the same for both).
TEST(RenderLabelFont, TheApicalVowelsIpaIsDrawnFromTheFallbackFont) {
  auto font = default_font();
  if (!font) GTEST_SKIP() << kLabelFontPath << " is not installed (Debian fonts-wqy-microhei)";
  if (!std::filesystem::exists(kLabelFallbackFontPath)) GTEST_SKIP() << kLabelFallbackFontPath << " is not installed (fonts-dejavu-core)";
  auto alone = LabelFont::open(kLabelFontPath, kSheetLabelPixelHeight, "");
  ASSERT_TRUE(alone) << alone.error();
  EXPECT_FALSE((*alone)->has_glyph(U'\u0285')) << "the premise: WenQuanYi Micro Hei has no ʅ";
  EXPECT_FALSE((*alone)->has_glyph(U'\u027F')) << "nor ɿ";
  EXPECT_TRUE(font->has_glyph(U'\u0285'));
  EXPECT_TRUE(font->has_glyph(U'\u027F'));
  const Ink retroflex = ink_of(*font, "ʅ"), apical = ink_of(*font, "ɿ"), box = ink_of(**alone, "ʅ");
  EXPECT_GT(retroflex.pixels, 5);
  EXPECT_GT(apical.pixels, 5);
  EXPECT_NE(retroflex.pixels * 100 + retroflex.bottom, apical.pixels * 100 + apical.bottom) << "ʅ and ɿ look alike";
  EXPECT_NE(retroflex.pixels, box.pixels) << "ʅ is drawn as the missing-glyph box";
  EXPECT_GT(font->width("-i [ʅ]"), font->width("-i []"));
}

// The characters of texts typed in Hanzi, which drill sheets are now made of (docs/records.md): each has a glyph in the
// label font, drawn with more ink than a letter and as its own picture, none of them the missing-glyph box.
TEST(RenderLabelFont, TheCharactersOfTextsTypedInHanziAreDrawnNotBoxes) {
  auto font = default_font();
  if (!font) GTEST_SKIP() << kLabelFontPath << " is not installed (Debian fonts-wqy-microhei)";
  auto alone = LabelFont::open(kLabelFontPath, kSheetLabelPixelHeight, "");
  ASSERT_TRUE(alone) << alone.error();
  const Ink box = ink_of(**alone, "ʅ"), letter = ink_of(*font, "a");
  std::set<int> distinct;
  const std::vector<std::pair<char32_t, std::string>> characters = {{U'知', "知"}, {U'道', "道"}, {U'资', "资"},
                                                                    {U'你', "你"}, {U'好', "好"}, {U'是', "是"}};
  for (const auto& [code_point, utf8] : characters) {
    EXPECT_TRUE(font->has_glyph(code_point)) << utf8;
    const Ink ink = ink_of(*font, utf8);
    EXPECT_GT(ink.pixels, letter.pixels) << utf8;
    EXPECT_NE(ink.pixels * 100 + ink.top, box.pixels * 100 + box.top) << utf8 << " is drawn as the missing-glyph box";
    distinct.insert(ink.pixels * 100 + ink.top);
  }
  EXPECT_EQ(distinct.size(), characters.size()) << "each character its own picture";
  EXPECT_GT(font->width("知 zhī"), font->width("zhī"));
}

TEST(RenderLabelFont, EveryToneMarkedVowelHasItsLetterAndAMarkAboveIt) {
  auto font = default_font();
  if (!font) GTEST_SKIP() << kLabelFontPath << " is not installed (Debian fonts-wqy-microhei)";
  // The font leaves ǎ ǐ ǒ ǔ ǘ ǚ ǜ blank and ǖ a bare macron; they are composed. Each vowel with a tone has more ink than
  // without and reaches higher (its mark), and the four tones of one vowel are four different pictures.
  const std::vector<std::pair<std::string, std::vector<std::string>>> vowels = {{"a", {"ā", "á", "ǎ", "à"}}, {"e", {"ē", "é", "ě", "è"}},
                                                                                {"o", {"ō", "ó", "ǒ", "ò"}}, {"u", {"ū", "ú", "ǔ", "ù"}},
                                                                                {"ü", {"ǖ", "ǘ", "ǚ", "ǜ"}}, {"ı", {"ī", "í", "ǐ", "ì"}}};
  for (const auto& [plain, toned] : vowels) {
    const Ink base = ink_of(*font, plain);
    ASSERT_GT(base.pixels, 5) << plain;
    std::set<int> distinct;
    for (const std::string& v : toned) {
      const Ink ink = ink_of(*font, v);
      EXPECT_GT(ink.pixels, base.pixels) << v;
      EXPECT_LT(ink.top, base.top) << v << ": the mark is above the letter";
      distinct.insert(ink.pixels * 100 + ink.top);
    }
    EXPECT_GE(distinct.size(), 3u) << plain << ": the tones look alike";
  }
}

TEST(RenderSheet, ByDefaultEachColumnIsALabelAboveTheMidView) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zī zhī");
  ASSERT_TRUE(clip);
  const std::size_t segments = clip->timeline.phonemes.size();
  ASSERT_EQ(segments, 4u);  // z, i, zh, i
  const SheetLayout layout = sheet_layout(*clip);
  ASSERT_EQ(layout.views, (std::vector<View>{View::mid}));
  ASSERT_EQ(layout.cells.size(), segments) << "one column per key frame";
  auto sheet = renderer()->render_sheet(*clip);
  ASSERT_TRUE(sheet) << sheet.error().message;
  EXPECT_EQ(sheet->width, kSheetGutterPx + int(segments) * (kSheetCellWidth + kSheetGutterPx));
  EXPECT_EQ(sheet->height, kSheetGutterPx + kSheetLabelHeight + kSheetCellHeight + kSheetGutterPx);
  ASSERT_EQ(renderer()->labels_off_reason(), "") << "the label font is part of the run packages";
  for (const SheetCell& cell : layout.cells) {
    const int x = layout.cell_x(cell), y = layout.label_y(cell);
    // The strip holds its label: text pixels on the strip's colour, and only there (the text's ink is centred).
    const int ink = count_not(*sheet, kSheetLabelRgba, x, y, x + kSheetCellWidth, y + kSheetLabelHeight);
    EXPECT_GT(ink, 150) << "label of segment " << cell.segment;
    EXPECT_EQ(count_not(*sheet, kSheetLabelRgba, x, y, x + 20, y + kSheetLabelHeight), 0) << "the label's left margin";
    // Below it, the segment's key frame in the mid view at the panel's size.
    const int py = layout.panel_y(cell, 0);
    auto alone = renderer()->render_frame(*clip, clip->timeline.phonemes[cell.segment].key_s, View::mid, kSheetCellWidth, kSheetCellHeight);
    ASSERT_TRUE(alone);
    // The same pixels but for the sheet's contact grid in the panel's top right corner (cutaway_test.cpp).
    constexpr int kGrid = 64;
    const auto outside_grid = [](const Image& image, int x0, int y0) {
      return count_foreground(image, x0, y0, x0 + kSheetCellWidth - kGrid, y0 + kSheetCellHeight) +
             count_foreground(image, x0 + kSheetCellWidth - kGrid, y0 + kGrid, x0 + kSheetCellWidth, y0 + kSheetCellHeight);
    };
    EXPECT_EQ(outside_grid(*sheet, x, py), outside_grid(*alone, 0, 0)) << cell.segment;
  }
  // zi's and zhi's columns differ in their labels, not only in their pictures.
  const auto strip = [&](const SheetCell& c) {
    std::vector<std::uint8_t> pixels;
    for (int y = layout.label_y(c); y < layout.label_y(c) + kSheetLabelHeight; ++y)
      pixels.insert(pixels.end(), sheet->rgba.begin() + long(sheet->offset(layout.cell_x(c), y)),
                    sheet->rgba.begin() + long(sheet->offset(layout.cell_x(c) + kSheetCellWidth, y)));
    return pixels;
  };
  EXPECT_NE(strip(layout.cells[0]), strip(layout.cells[2]));
}

TEST(RenderSheet, BadViewsAreRefusedBeforeAnythingIsDrawn) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  const std::vector<std::vector<View>> refused = {
      {}, {View::both}, {View::mid, View::mid}, {View::front, View::side, View::mid, View::front}};
  for (const std::vector<View>& views : refused) {
    auto r = renderer()->render_sheet(*clip, views);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind, RenderError::Kind::bad_request);
    EXPECT_EQ(r.error().message.rfind("sheet views: ", 0), 0u) << r.error().message;
  }
}

}  // namespace
}  // namespace fayin::render
