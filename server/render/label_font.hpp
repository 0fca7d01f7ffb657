#pragma once
// Text drawn into rendered images (the contact sheet's labels), with FreeType from one font file: by default
// WenQuanYi Micro Hei (Debian fonts-wqy-microhei), which has the Hanzi, the middle dot and most tone-marked pinyin
// vowels (its broken ǎ ǐ ǒ ǔ ǖ ǘ ǚ ǜ are composed from a base letter and a mark, see draw()). FAYIN_LABEL_FONT names
// another file. It lacks the IPA of the apical vowels (-i [ɿ] U+027F, -i [ʅ] U+0285: fc-query's charset has nothing
// in 0250-02AF), so a second font, DejaVu Sans (Debian fonts-dejavu-core), draws what the first has no glyph for.
// No FreeType header here.
#include <array>
#include <cstdint>
#include <expected>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "render/image.hpp"

struct FT_GlyphSlotRec_;  // FreeType's glyph slot (FT_GlyphSlot), declared here so that no FreeType header is needed

namespace fayin::render {

inline constexpr const char* kLabelFontPath = "/usr/share/fonts/truetype/wqy/wqy-microhei.ttc";
inline constexpr const char* kLabelFontVariable = "FAYIN_LABEL_FONT";
// Drawn from for code points the label font has no glyph for; optional (without it they draw the missing-glyph box).
inline constexpr const char* kLabelFallbackFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// FAYIN_LABEL_FONT when it is set, else kLabelFontPath.
std::string label_font_path();

// A rectangle of pixels: x in [x0, x1), y in [y0, y1).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

class LabelFont {
 public:
  // Opens face 0 of the file (a TrueType collection's first font) at pixel_height pixels per em, and face 0 of
  // fallback_path when that opens (it is optional). Errors name the file and FreeType's error: "/x.ttf: cannot open
  // resource (FreeType error 0x01)".
  static std::expected<std::unique_ptr<LabelFont>, std::string> open(const std::string& path, int pixel_height,
                                                                     const std::string& fallback_path = kLabelFallbackFontPath);
  // Whether a code point is drawn with a glyph of the font or the fallback (not the missing-glyph box).
  bool has_glyph(char32_t c) const;
  ~LabelFont();

  LabelFont(const LabelFont&) = delete;
  LabelFont& operator=(const LabelFont&) = delete;

  // The advance width in pixels of UTF-8 text as draw() sets it (invalid UTF-8 is drawn as nothing).
  int width(std::string_view utf8);
  // Pixels above and below the baseline that the font's glyphs reach (FreeType's ascender and descender).
  int ascender_px() const;
  int descender_px() const;

  // Draws text with its pen starting at (x, baseline_y), its glyphs' coverage blending rgb over the image, and
  // nothing outside clip (nor outside the image). Code points the font lacks draw its missing-glyph box; a
  // tone-marked vowel whose glyph has lost its letter (WenQuanYi Micro Hei's ǎ ǐ ǒ ǔ ǖ ǘ ǚ ǜ) is drawn as its
  // base letter with the tone mark centred above it.
  void draw(Image& image, std::string_view utf8, int x, int baseline_y, const std::array<std::uint8_t, 3>& rgb, const PixelBox& clip);

 private:
  struct Face;
  explicit LabelFont(std::unique_ptr<Face> face);
  // Loads a code point's glyph into the slot of the font, or of the fallback when only it has one (rendered to a grey
  // bitmap when render); false on an error. slot() is where it went.
  bool load(char32_t c, bool render);
  ::FT_GlyphSlotRec_* slot() const;
  // For a tone-marked vowel whose glyph in this font has less ink than its letter without the mark (a broken
  // glyph), the letter to compose it from; else nothing.
  std::optional<char32_t> composed_base(char32_t c);
  // Blends the slot's bitmap with its top-left corner at (left, top).
  void blend(Image& image, int left, int top, const std::array<std::uint8_t, 3>& rgb, const PixelBox& clip) const;
  std::unique_ptr<Face> face_;
};

}  // namespace fayin::render
