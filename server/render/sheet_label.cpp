#include "render/sheet_label.hpp"

#include <fmt/format.h>

#include "text/pinyin.hpp"
#include "text/tone_marks.hpp"
#include "text/utf8.hpp"

namespace fayin::render {
namespace {

bool written_in_hanzi(std::string_view source) {
  const auto code_points = text::decode_utf8(source);
  if (!code_points) return false;
  for (const text::CodePoint& c : *code_points)
    if (!text::is_pinyin_code_point(c.value)) return true;
  return false;
}

}  // namespace

std::string_view phoneme_label(std::string_view id) {
  if (id == "iii") return "-i [ʅ]";
  if (id == "ii") return "-i [ɿ]";
  if (id == "v") return "ü";
  return id;
}

std::string sheet_label(const stream::Clip& clip, std::size_t segment) {
  const synth::TimedPhoneme& p = clip.timeline.phonemes.at(segment);
  std::string syllable;
  if (p.syllable >= 0 && static_cast<std::size_t>(p.syllable) < clip.syllables.size()) {
    const text::Syllable& s = clip.syllables[static_cast<std::size_t>(p.syllable)];
    syllable = text::tone_marked_pinyin(s.pinyin);
    if (written_in_hanzi(s.source)) syllable = s.source + " " + syllable;
  }
  if (syllable.empty()) return fmt::format("{} · {:.2f} s", phoneme_label(p.phoneme), p.key_s);
  return fmt::format("{} · {} · {:.2f} s", syllable, phoneme_label(p.phoneme), p.key_s);
}

}  // namespace fayin::render
