#include "http/static_files.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <functional>
#include <iterator>

#include "http/mime.hpp"

namespace fayin::http {
namespace fs = std::filesystem;
namespace {

bool has_dot_segment(std::string_view path) {
  for (std::size_t i = 0; i < path.size(); ++i)
    if (path[i] == '.' && (i == 0 || path[i - 1] == '/')) return true;
  return false;
}

// True when child lies inside root (both canonical), compared component by component, not as strings
// ("/web-other" is not inside "/web").
bool is_inside(const fs::path& root, const fs::path& child) {
  auto r = root.begin();
  auto c = child.begin();
  for (; r != root.end(); ++r, ++c)
    if (c == child.end() || *r != *c) return false;
  return true;
}

std::string etag_for(std::uintmax_t size, fs::file_time_type mtime) {
  const auto ticks = static_cast<std::uint64_t>(mtime.time_since_epoch().count());
  const auto hash = std::hash<std::string>{}(fmt::format("{}:{}", size, ticks));
  return fmt::format("\"{:x}-{:016x}\"", size, hash);
}

// If-None-Match holds "*" or a comma-separated list of tags, possibly weak (W/"..."); weak comparison is
// what RFC 9110 §13.1.2 asks for here.
bool none_match_hits(std::string_view header, std::string_view etag) {
  while (!header.empty()) {
    const auto comma = header.find(',');
    std::string_view tag = header.substr(0, comma);
    header = comma == std::string_view::npos ? std::string_view{} : header.substr(comma + 1);
    while (!tag.empty() && tag.front() == ' ') tag.remove_prefix(1);
    while (!tag.empty() && tag.back() == ' ') tag.remove_suffix(1);
    if (tag.starts_with("W/")) tag.remove_prefix(2);
    if (tag == "*" || tag == etag) return true;
  }
  return false;
}

}  // namespace

std::optional<ApiResponse> serve_static(const fs::path& web_root, std::string_view path, std::string_view if_none_match) {
  if (path == "/") path = "/index.html";
  if (!path.starts_with('/') || has_dot_segment(path)) return std::nullopt;
  std::error_code ec;
  const fs::path file = fs::canonical(web_root / fs::path(path.substr(1)), ec);
  if (ec || !is_inside(web_root, file)) return std::nullopt;
  const auto status = fs::status(file, ec);
  if (ec || !fs::is_regular_file(status)) return std::nullopt;
  const auto size = fs::file_size(file, ec);
  if (ec || size > kMaxStaticFileBytes) return std::nullopt;
  const auto mtime = fs::last_write_time(file, ec);
  if (ec) return std::nullopt;

  const std::string name = file.filename().string();
  ApiResponse response;
  response.content_type = std::string(mime_type(name));
  const bool html = name.ends_with(".html");
  const std::string etag = etag_for(size, mtime);
  response.headers = {{"Cache-Control", html ? "no-cache" : "public, max-age=3600"}, {"ETag", etag}};
  if (!if_none_match.empty() && none_match_hits(if_none_match, etag)) {
    response.status = 304;
    return response;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  response.body.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return response;
}

}  // namespace fayin::http
