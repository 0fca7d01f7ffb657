#pragma once
// Web assets from one directory: GET/HEAD of a path outside /api/. No Beast: the answer is an ApiResponse.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "http/api.hpp"

namespace fayin::http {

// Largest file served; web assets are small and are read whole into the response.
inline constexpr std::uintmax_t kMaxStaticFileBytes = 32u * 1024 * 1024;

// The response for a decoded request path ("/" is "/index.html"), or nullopt when no servable file is there:
// missing, a directory, a dotfile or a path under a dot-directory, larger than kMaxStaticFileBytes, or one
// that resolves (through ".." or symlinks) outside web_root. web_root must be canonical.
// A matching If-None-Match gives 304 without a body. HTML is "no-cache" (so a new release shows at once),
// everything else "public, max-age=3600"; the ETag is strong, from the file's size and modification time.
std::optional<ApiResponse> serve_static(const std::filesystem::path& web_root, std::string_view path, std::string_view if_none_match);

}  // namespace fayin::http
