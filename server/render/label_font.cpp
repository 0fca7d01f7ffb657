#include "render/label_font.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <fmt/format.h>
#include <algorithm>
#include <cstdlib>
#include <optional>
#include <unordered_map>

#include "text/pinyin.hpp"
#include "text/utf8.hpp"

namespace fayin::render {
namespace {

// FreeType's message for an error, made the way fterrors.h describes (Debian builds FreeType without
// FT_CONFIG_OPTION_ERROR_STRINGS, so FT_Error_String says nothing); null for an unknown code.
const char* ft_error_message(FT_Error error) {
  // clang-format off
#undef FTERRORS_H_
#define FT_ERROR_START_LIST switch (error) {
#define FT_ERRORDEF(name, value, text) case value: return text;
#define FT_ERROR_END_LIST }
#include FT_ERRORS_H
  // clang-format on
  return nullptr;
}

std::string ft_error(FT_Error e) {
  if (const char* message = ft_error_message(e)) return fmt::format("{} (FreeType error 0x{:02x})", message, static_cast<unsigned>(e));
  return fmt::format("FreeType error 0x{:02x}", static_cast<unsigned>(e));
}

}  // namespace

std::string label_font_path() {
  const char* set = std::getenv(kLabelFontVariable);
  return set != nullptr ? std::string(set) : std::string(kLabelFontPath);
}

struct LabelFont::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  FT_Face fallback = nullptr;                 // null without one
  FT_Face loaded = nullptr;                   // the face whose slot holds the glyph last loaded
  std::unordered_map<char32_t, bool> broken;  // tone-marked vowels checked so far: is the font's glyph broken?
  ~Face() {
    if (fallback != nullptr) FT_Done_Face(fallback);
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

LabelFont::LabelFont(std::unique_ptr<Face> face) : face_(std::move(face)) {}
LabelFont::~LabelFont() = default;

std::expected<std::unique_ptr<LabelFont>, std::string> LabelFont::open(const std::string& path, int pixel_height,
                                                                       const std::string& fallback_path) {
  auto f = std::make_unique<Face>();
  if (FT_Error e = FT_Init_FreeType(&f->library); e != 0) return std::unexpected("FreeType: " + ft_error(e));
  if (FT_Error e = FT_New_Face(f->library, path.c_str(), 0, &f->face); e != 0) {
    f->face = nullptr;
    return std::unexpected(path + ": " + ft_error(e));
  }
  if (FT_Error e = FT_Set_Pixel_Sizes(f->face, 0, static_cast<FT_UInt>(pixel_height)); e != 0)
    return std::unexpected(fmt::format("{}: no {} pixel size: {}", path, pixel_height, ft_error(e)));
  f->loaded = f->face;
  if (!fallback_path.empty() && FT_New_Face(f->library, fallback_path.c_str(), 0, &f->fallback) != 0) f->fallback = nullptr;
  if (f->fallback != nullptr && FT_Set_Pixel_Sizes(f->fallback, 0, static_cast<FT_UInt>(pixel_height)) != 0) {
    FT_Done_Face(f->fallback);
    f->fallback = nullptr;
  }
  return std::unique_ptr<LabelFont>(new LabelFont(std::move(f)));
}

int LabelFont::ascender_px() const { return static_cast<int>(face_->face->size->metrics.ascender >> 6); }
int LabelFont::descender_px() const { return static_cast<int>(-(face_->face->size->metrics.descender >> 6)); }

namespace {

// The tone-marked vowels as a base letter and a tone (1-4), for fonts whose precomposed glyph is broken: WenQuanYi
// Micro Hei maps ǎ ǐ ǒ ǔ ǘ ǚ ǜ to empty glyphs and ǖ to a macron alone (measured: 0 x 0 and 4 x 2 bitmaps at 14
// pixels), so "hǎo" and "lǜ" would lose their vowel. i takes the dotless ı under its mark.
struct ToneComposition {
  char32_t base;
  int tone;
};

std::optional<ToneComposition> tone_composition(char32_t c) {
  for (const char32_t base : std::u32string_view(U"aeiouü"))
    for (int tone = 1; tone <= 4; ++tone)
      if (text::tone_marked_vowel(base, tone) == c) return ToneComposition{base == U'i' ? U'ı' : base, tone};
  return std::nullopt;
}

// The marks a tone may be drawn with, tried in order: the spacing modifier letters (the bopomofo tone marks, in
// every CJK font), then the combining marks. WenQuanYi Micro Hei has ˉ and ˇ, and of the rest only the combining
// acute and grave.
constexpr std::array<std::array<char32_t, 2>, 4> kToneMarks = {{
    {U'\u02C9', U'\u0304'},
    {U'\u02CA', U'\u0301'},
    {U'\u02C7', U'\u030C'},
    {U'\u02CB', U'\u0300'},
}};

// The coverage of the slot's rendered bitmap, summed.
long ink(FT_GlyphSlot g) {
  long sum = 0;
  const FT_Bitmap& b = g->bitmap;
  for (unsigned r = 0; r < b.rows; ++r)
    for (unsigned c = 0; c < b.width; ++c) sum += b.buffer[static_cast<std::ptrdiff_t>(r) * b.pitch + c];
  return sum;
}

}  // namespace

std::optional<char32_t> LabelFont::composed_base(char32_t c) {
  const auto composition = tone_composition(c);
  if (!composition) return std::nullopt;
  const auto known = face_->broken.find(c);
  if (known != face_->broken.end()) return known->second ? std::optional(composition->base) : std::nullopt;
  // A glyph with less ink than its letter without the mark has lost the letter.
  long marked = -1, plain = -1;
  if (load(c, true)) marked = ink(slot());
  if (load(composition->base, true)) plain = ink(slot());
  const bool broken = plain > 0 && marked < plain;
  face_->broken.emplace(c, broken);
  return broken ? std::optional(composition->base) : std::nullopt;
}

bool LabelFont::has_glyph(char32_t c) const {
  return FT_Get_Char_Index(face_->face, c) != 0 || (face_->fallback != nullptr && FT_Get_Char_Index(face_->fallback, c) != 0);
}

FT_GlyphSlot LabelFont::slot() const { return face_->loaded->glyph; }

bool LabelFont::load(char32_t c, bool render) {
  const bool fallback = FT_Get_Char_Index(face_->face, c) == 0 && face_->fallback != nullptr && FT_Get_Char_Index(face_->fallback, c) != 0;
  face_->loaded = fallback ? face_->fallback : face_->face;
  if (FT_Load_Char(face_->loaded, c, FT_LOAD_NO_BITMAP) != 0) return false;
  return !render || FT_Render_Glyph(slot(), FT_RENDER_MODE_NORMAL) == 0;
}

int LabelFont::width(std::string_view utf8) {
  const auto code_points = text::decode_utf8(utf8);
  if (!code_points) return 0;
  long advance = 0;
  for (const text::CodePoint& c : *code_points)
    if (load(composed_base(c.value).value_or(c.value), false)) advance += slot()->advance.x;
  return static_cast<int>(advance >> 6);
}

void LabelFont::blend(Image& image, int left, int top, const std::array<std::uint8_t, 3>& rgb, const PixelBox& clip) const {
  const FT_Bitmap& b = slot()->bitmap;
  if (b.pixel_mode != FT_PIXEL_MODE_GRAY) return;
  const int x0 = std::max(clip.x0, 0), y0 = std::max(clip.y0, 0);
  const int x1 = std::min(clip.x1, image.width), y1 = std::min(clip.y1, image.height);
  for (int r = 0; r < static_cast<int>(b.rows); ++r) {
    const int y = top + r;
    if (y < y0 || y >= y1) continue;
    for (int col = 0; col < static_cast<int>(b.width); ++col) {
      const int px = left + col;
      if (px < x0 || px >= x1) continue;
      const int coverage = b.buffer[static_cast<std::ptrdiff_t>(r) * b.pitch + col];
      if (coverage == 0) continue;
      std::uint8_t* p = image.rgba.data() + image.offset(px, y);
      for (std::size_t k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((rgb[k] * coverage + p[k] * (255 - coverage) + 127) / 255);
    }
  }
}

void LabelFont::draw(Image& image, std::string_view utf8, int x, int baseline_y, const std::array<std::uint8_t, 3>& rgb,
                     const PixelBox& clip) {
  const auto code_points = text::decode_utf8(utf8);
  if (!code_points) return;
  long pen_26_6 = static_cast<long>(x) << 6;
  for (const text::CodePoint& c : *code_points) {
    const std::optional<char32_t> base = composed_base(c.value);
    if (!load(base.value_or(c.value), true)) continue;
    const FT_GlyphSlot g = slot();
    const int left = static_cast<int>(pen_26_6 >> 6) + g->bitmap_left, top = baseline_y - g->bitmap_top;
    const int base_width = static_cast<int>(g->bitmap.width);
    const long advance = g->advance.x;
    blend(image, left, top, rgb, clip);
    if (base)
      // The mark centred over the base letter, one pixel above it.
      for (const char32_t mark : kToneMarks[static_cast<std::size_t>(tone_composition(c.value)->tone - 1)]) {
        if (!load(mark, true) || slot()->bitmap.rows == 0) continue;
        const FT_Bitmap& m = slot()->bitmap;
        blend(image, left + (base_width - static_cast<int>(m.width)) / 2, top - 1 - static_cast<int>(m.rows), rgb, clip);
        break;
      }
    pen_26_6 += advance;
  }
}

}  // namespace fayin::render
