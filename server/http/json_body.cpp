#include "http/json_body.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

namespace fayin::http {

std::string media_type(std::string_view content_type) {
  content_type = content_type.substr(0, content_type.find(';'));
  while (!content_type.empty() && std::isspace(static_cast<unsigned char>(content_type.back()))) content_type.remove_suffix(1);
  while (!content_type.empty() && std::isspace(static_cast<unsigned char>(content_type.front()))) content_type.remove_prefix(1);
  std::string lower(content_type);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower;
}

namespace {

// Quoted in an error detail: enough to recognise, never a whole header.
constexpr std::size_t kQuotedChars = 64;

}  // namespace

std::optional<std::size_t> find_nesting_over(std::string_view text, std::size_t max_depth) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;  // the escaped character cannot end the string
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

std::expected<nlohmann::json, ApiResponse> parse_json_body(const ApiRequest& request, std::size_t max_depth) {
  if (media_type(request.content_type) != "application/json")
    return std::unexpected(error_response(415, "unsupported_media_type",
                                          fmt::format("the body must be sent as Content-Type application/json, not '{}'",
                                                      std::string_view(request.content_type).substr(0, kQuotedChars))));
  if (const auto offset = find_nesting_over(request.body, max_depth))
    return std::unexpected(
        error_response(400, "json_too_deep", fmt::format("the JSON body nests deeper than {} levels at byte {}", max_depth, *offset)));
  try {
    return nlohmann::json::parse(request.body);
  } catch (const nlohmann::json::parse_error& e) {
    return std::unexpected(error_response(400, "malformed_json", fmt::format("the JSON body is malformed at byte {}", e.byte)));
  } catch (const nlohmann::json::out_of_range&) {
    // nlohmann reports a number past double's range ("1e400") as out_of_range 406, not as a parse_error; it
    // escaped to the session as a 500 (found by fuzz/json_body_fuzz.cpp).
    return std::unexpected(error_response(400, "malformed_json", "the JSON body holds a number outside the range of a double"));
  }
}

}  // namespace fayin::http
