#pragma once
// The label of a contact sheet's column: what is said, which phoneme, when ("zhī · zh · 0.15 s").
#include <cstddef>
#include <string>
#include <string_view>

#include "stream/clip.hpp"

namespace fayin::render {

// The segment's syllable in tone-marked pinyin (after its Hanzi when the text wrote it so: "知 zhī"), its phoneme
// as a teacher reads it (phoneme_label) and its key time in seconds to two decimals, parted by middle dots:
// "zhī · zh · 0.15 s", "zhī · -i [ʅ] · 0.31 s". Without a syllable (a recording's segment) the phoneme and the time:
// "zh · 0.15 s".
std::string sheet_label(const stream::Clip& clip, std::size_t segment);

// A phoneme id as pinyin textbooks write it, as the browser does (web/js/ui/phoneme_label.js): the apical vowels as
// -i with their IPA ("iii" -i [ʅ] of zhi chi shi ri, "ii" -i [ɿ] of zi ci si), "v" as ü; any other id as it is.
std::string_view phoneme_label(std::string_view id);

}  // namespace fayin::render
