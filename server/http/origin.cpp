#include "http/origin.hpp"

#include <fmt/format.h>

namespace fayin::http {
namespace {

bool changes_state(std::string_view method) { return method != "GET" && method != "HEAD" && method != "OPTIONS"; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

// "https://host:port" → "host:port" when the scheme is allowed, else nullopt. Origins carry no path.
std::optional<std::string_view> origin_authority(std::string_view origin, bool tls) {
  for (std::string_view scheme : {"https://", "http://"}) {
    if (!origin.starts_with(scheme)) continue;
    if (tls && scheme == "http://") return std::nullopt;
    std::string_view authority = origin.substr(scheme.size());
    if (authority.empty() || authority.find('/') != std::string_view::npos) return std::nullopt;
    return authority;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> origin_refusal(const OriginRequest& r) {
  if (!r.websocket && !changes_state(r.method)) return std::nullopt;
  const std::string_view what = r.websocket ? "the WebSocket handshake" : "a request that changes state";
  if (r.origin.empty()) {
    if (!r.has_cookie) return std::nullopt;
    return fmt::format("Origin: {} with a session cookie must name this server; the header is missing", what);
  }
  const auto authority = origin_authority(r.origin, r.tls);
  if (!authority || r.host.empty() || !iequals(*authority, r.host))
    return fmt::format("Origin: '{}' is not this server ({}{}); {} must come from its own pages",
                       r.origin.substr(0, 200), r.tls ? "https://" : "http://", r.host.substr(0, 200), what);
  return std::nullopt;
}

}  // namespace fayin::http
