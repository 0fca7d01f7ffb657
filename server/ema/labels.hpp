#pragma once
// Segment label files, all read into [start, end) segments in seconds:
// - MOCHA .lab: "start end label" per line, seconds.
// - xlabel / ESPS: header lines up to a line "#", then "end_time colour label" per line; a segment runs from
//   the previous end (0 for the first) to its own end.
// - HTK: "start end label [score ...]" per line, times in 100 ns units.
// - Praat TextGrid, long ("intervals [1]:" / xmin = ...) and short (bare values) text forms; one interval
//   tier, chosen by name or the first one; empty intervals are dropped.
// - Carstens tag files ("time<TAB>wav<TAB>TagN"): consecutive pairs of tags bracket one segment.
#include <expected>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "ema/ema_error.hpp"

namespace fayin::ema {

struct Segment {
  std::string label;
  double start_s = 0;
  double end_s = 0;
  double key_s = std::numeric_limits<double>::quiet_NaN();  // the key frame's time, once computed
  int line = 0;                                             // the label file's line it came from (0 for labels stored inside a recording)
};

enum class LabelFormat { mocha_lab, xlabel, htk, textgrid, carstens_tags };

std::expected<LabelFormat, std::string> parse_label_format(std::string_view name);

// text is the file's content; name names it in errors; tier picks a TextGrid tier ("" = the first interval
// tier); pair_names names the segments of a tag file in order (missing ones are "tagA-tagB").
std::expected<std::vector<Segment>, EmaError> read_labels(std::string_view text, std::string_view name, LabelFormat format,
                                                          std::string_view tier = "", const std::vector<std::string>& pair_names = {});

}  // namespace fayin::ema
