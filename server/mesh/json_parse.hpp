#pragma once
// JSON from untrusted files (glTF chunks, manifests) with the nesting depth bounded while parsing, so that a
// hostile file can neither exhaust the stack of a recursive walk nor build a deep tree.
#include <cstddef>
#include <expected>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace fayin::mesh {

// Deeper than any glTF or manifest fayin reads (glTF nests about 6 levels).
inline constexpr std::size_t kMaxJsonDepth = 64;

// The parsed document, or a one-line reason ("nested deeper than 64 levels", nlohmann's parse error).
std::expected<nlohmann::json, std::string> parse_json_bounded(std::string_view text, std::size_t max_depth = kMaxJsonDepth);

}  // namespace fayin::mesh
