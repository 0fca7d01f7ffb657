#pragma once
// A request target ("/api/v1/clips/ab%2012?speaker=s01&x") split into a percent-decoded path and query.
#include <expected>
#include <map>
#include <string>
#include <string_view>

namespace fayin::http {

struct Target {
  std::string path;                          // percent-decoded, starts with '/'
  std::map<std::string, std::string> query;  // percent-decoded, '+' read as a space; a later key wins
};

// The decoded text, or a sentence saying why it is refused (a '%' not followed by two hex digits, or NUL).
std::expected<std::string, std::string> percent_decode(std::string_view text, bool plus_is_space);

// The target split and decoded, or a sentence saying why it is refused: not origin-form ("/..."), invalid
// percent-encoding, NUL, or a ".." segment (refused here so no handler or file lookup ever sees one).
std::expected<Target, std::string> parse_target(std::string_view target);

}  // namespace fayin::http
