#pragma once
// Helpers shared by the hand-written SVG plots (trajectories, the paper's Fig. 3).
#include <string>
#include <string_view>

namespace fayin::report {

// Text safe inside an SVG element or attribute: < > & " escaped.
std::string xml_escape(std::string_view s);

}  // namespace fayin::report
