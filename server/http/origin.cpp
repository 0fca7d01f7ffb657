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

// "name:port" → "name"; "[::1]:8080" → "[::1]".
std::string_view host_name(std::string_view host) {
  if (host.starts_with('[')) return host.substr(0, host.find(']') + 1);
  return host.substr(0, host.rfind(':') == std::string_view::npos ? host.size() : host.rfind(':'));
}

bool ipv4_literal(std::string_view name) {
  int dots = 0, digits = 0;
  for (char c : name) {
    if (c == '.') {
      if (digits == 0) return false;
      ++dots;
      digits = 0;
    } else if (c >= '0' && c <= '9') {
      if (++digits > 3) return false;
    } else {
      return false;
    }
  }
  return dots == 3 && digits > 0;
}

}  // namespace

std::optional<std::string> host_refusal(std::string_view host, std::span<const std::string> public_hosts) {
  const std::string_view name = host_name(host);
  if (ipv4_literal(name) || (name.size() > 2 && name.front() == '[' && name.back() == ']') || iequals(name, "localhost"))
    return std::nullopt;
  for (const std::string& allowed : public_hosts)
    if (iequals(name, allowed)) return std::nullopt;
  if (host.empty()) return std::string("Host: the header is required");
  return fmt::format("Host: '{}' is not a name of this server (an IP address, localhost, or a --public-host name is expected)",
                     host.substr(0, 200));
}

std::optional<std::string> origin_refusal(const OriginRequest& r) {
  if (!r.websocket && !changes_state(r.method)) return std::nullopt;
  const std::string_view what = r.websocket ? "the WebSocket handshake" : "a request that changes state";
  if (r.origin.empty()) {
    if (!r.has_cookie) return std::nullopt;
    return fmt::format("Origin: {} with a session cookie must name this server; the header is missing", what);
  }
  const auto authority = origin_authority(r.origin, r.tls);
  if (!authority || r.host.empty() || !iequals(*authority, r.host))
    return fmt::format("Origin: '{}' is not this server ({}{}); {} must come from its own pages", r.origin.substr(0, 200),
                       r.tls ? "https://" : "http://", r.host.substr(0, 200), what);
  return std::nullopt;
}

}  // namespace fayin::http
