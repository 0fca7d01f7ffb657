#pragma once
// The label of a contact sheet's column: what is said, which phoneme, when ("zhī · zh · 0.15 s").
#include <cstddef>
#include <string>
#include <string_view>

#include "stream/clip.hpp"

namespace fayin::render {

// The segment's syllable in tone-marked pinyin (after its Hanzi when the text wrote it so: "知 zhī"), its phoneme
// id and its key time in seconds to two decimals, parted by middle dots: "zhī · zh · 0.15 s". Without a syllable
// (a recording's segment) the phoneme and the time: "zh · 0.15 s".
std::string sheet_label(const stream::Clip& clip, std::size_t segment);

}  // namespace fayin::render
