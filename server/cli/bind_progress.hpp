#pragma once
// The progress line `fayin deform` and `fayin serve` print on stderr while a head's weights are computed.
#include <iosfwd>

#include "deform/head_binding.hpp"

namespace fayin::cli {

// "\rfayin: binding tongue weights: 2048/2234 vertices", ending the line when a part is done.
deform::BindProgress bind_progress(std::ostream& err);

}  // namespace fayin::cli
