#pragma once
// Helpers shared by the command line's hand-written SVG plots (trajectories, the paper's Fig. 3).
#include <string>
#include <string_view>

namespace fayin::cli {

// Text safe inside an SVG element or attribute: < > & " escaped.
std::string xml_escape(std::string_view s);

}  // namespace fayin::cli
