#pragma once
// The one error the text front end reports: which token, where, and what is wrong with it.
#include <cstddef>
#include <string>

namespace fayin::text {

struct TextError {
  std::string token;       // the offending token as written ("zhx1", "龘"); bytes of invalid UTF-8 as "\xff"
  std::size_t column = 0;  // 1-based code point column of the token; for invalid UTF-8, the byte column
  std::string message;     // lower case, no trailing period: "not a Mandarin syllable"
};

// One line for a log or stderr: text: "zhx1" at column 5: not a Mandarin syllable
std::string format_error(const TextError& error);

}  // namespace fayin::text
