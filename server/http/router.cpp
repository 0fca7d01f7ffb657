#include "http/router.hpp"

#include <algorithm>

namespace fayin::http {
namespace {

// "/a/b/" -> {"a", "b", ""}: empty segments are kept so "/clips/" does not match "/clips/{id}".
std::vector<std::string_view> split_segments(std::string_view path) {
  std::vector<std::string_view> segments;
  if (path.starts_with('/')) path.remove_prefix(1);
  for (;;) {
    const auto slash = path.find('/');
    segments.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) return segments;
    path.remove_prefix(slash + 1);
  }
}

// One pattern segment: a literal, or "prefix{name}suffix" capturing a non-empty middle.
struct Segment {
  std::string_view literal;  // whole segment when name is empty
  std::string_view name;
  std::string_view prefix;
  std::string_view suffix;
};

Segment parse_segment(std::string_view text) {
  const auto open = text.find('{');
  const auto close = text.find('}', open);
  if (open == std::string_view::npos || close == std::string_view::npos) return {.literal = text, .name = {}, .prefix = {}, .suffix = {}};
  return {.literal = {}, .name = text.substr(open + 1, close - open - 1), .prefix = text.substr(0, open), .suffix = text.substr(close + 1)};
}

// Literal segments matched, or nullopt when the pattern does not take the path; more literals = more specific.
std::optional<int> match_pattern(std::string_view pattern, const std::vector<std::string_view>& path,
                                 std::map<std::string, std::string>& params) {
  const auto segments = split_segments(pattern);
  if (segments.size() != path.size()) return std::nullopt;
  int literals = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment segment = parse_segment(segments[i]);
    const std::string_view part = path[i];
    if (segment.name.empty()) {
      if (segment.literal != part) return std::nullopt;
      ++literals;
      continue;
    }
    const bool fits =
        part.size() > segment.prefix.size() + segment.suffix.size() && part.starts_with(segment.prefix) && part.ends_with(segment.suffix);
    if (!fits) return std::nullopt;
    params[std::string(segment.name)] =
        std::string(part.substr(segment.prefix.size(), part.size() - segment.prefix.size() - segment.suffix.size()));
  }
  return literals;
}

}  // namespace

void Router::add(std::string method, std::string pattern, std::string summary, Handler handler) {
  for (Route& route : routes_)
    if (route.method == method && route.pattern == pattern) {
      route.summary = std::move(summary);
      route.handler = std::move(handler);
      return;
    }
  routes_.push_back(Route{std::move(method), std::move(pattern), std::move(summary), std::move(handler)});
}

// HEAD is answered by a GET route when no HEAD route exists (the session sends the headers only), so GET
// routes list HEAD among their allowed methods.
RouteMatch Router::match(std::string_view method, std::string_view path) const {
  const auto parts = split_segments(path);
  RouteMatch best;
  int best_literals = -1;
  const Route* head_fallback = nullptr;
  std::map<std::string, std::string> head_fallback_params;
  int head_fallback_literals = -1;
  for (const Route& route : routes_) {
    std::map<std::string, std::string> params;
    const auto literals = match_pattern(route.pattern, parts, params);
    if (!literals) continue;
    const auto note_allowed = [&best](std::string_view m) {
      if (std::find(best.allowed_methods.begin(), best.allowed_methods.end(), m) == best.allowed_methods.end())
        best.allowed_methods.emplace_back(m);
    };
    note_allowed(route.method);
    if (route.method == "GET") note_allowed("HEAD");
    if (route.method == method && *literals > best_literals) {
      best.route = &route;
      best.params = std::move(params);
      best_literals = *literals;
    } else if (method == "HEAD" && route.method == "GET" && *literals > head_fallback_literals) {
      head_fallback = &route;
      head_fallback_params = std::move(params);
      head_fallback_literals = *literals;
    }
  }
  if (!best.route && head_fallback) {
    best.route = head_fallback;
    best.params = std::move(head_fallback_params);
  }
  if (best.route) best.allowed_methods.clear();
  return best;
}

}  // namespace fayin::http
