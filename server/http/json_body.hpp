#pragma once
// The JSON body of a request, checked before it becomes a DOM: nlohmann-json accepts unlimited nesting and
// its dump() and destructor recurse, so a body nested deeper than max_depth is refused by a pre-scan.
#include <cstddef>
#include <expected>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "http/api.hpp"

namespace fayin::http {

// Deepest array/object nesting a request body may have; the API's documents nest 4 levels at most.
inline constexpr std::size_t kMaxJsonDepth = 32;

// The parsed body, or the response to send instead: 415 when Content-Type is not application/json,
// 400 "json_too_deep" naming the depth and byte offset, 400 "malformed_json" naming the byte position.
std::expected<nlohmann::json, ApiResponse> parse_json_body(const ApiRequest& request, std::size_t max_depth = kMaxJsonDepth);

// The media type of a Content-Type without its parameters, lower-case: "Application/JSON; charset=utf-8" ->
// "application/json" (the body of a PUT of attempt audio is checked likewise, api/error_record_routes.cpp).
std::string media_type(std::string_view content_type);

// The byte offset (0-based) at which text first nests deeper than max_depth, or nullopt. Brackets inside
// strings (with their escapes) do not count. Malformed text is left to the parser.
std::optional<std::size_t> find_nesting_over(std::string_view text, std::size_t max_depth);

}  // namespace fayin::http
