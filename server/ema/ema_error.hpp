#pragma once
// What the EMA readers and processing steps return when an input is truncated, corrupt or inconsistent:
// one lower-case line that names the file, the byte offset or line, and what was expected.
#include <string>

namespace fayin::ema {

struct EmaError {
  std::string message;  // "ema: 0021.pos: byte 402: truncated frame 12 (expected 448 bytes, 100 left)"
};

}  // namespace fayin::ema
