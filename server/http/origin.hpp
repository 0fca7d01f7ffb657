#pragma once
// Cross-site request forgery: a request that changes state (any method but GET, HEAD, OPTIONS) and the
// WebSocket handshake must come from a page of this server. Browsers send Origin on every such request, so
//   - an Origin must name this server: its host[:port] equal to the Host header, and https when the connection
//     is TLS (over plain HTTP either scheme is taken, for a TLS proxy in front, issue 9);
//   - a request without Origin is taken only when it carries no cookie (a non-browser client: curl, the tests);
//     with the session cookie and no Origin it is refused, since no browser we serve sends that.
// Session cookies are also SameSite=Strict; this check is the second wall.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace fayin::http {

struct OriginRequest {
  std::string_view method;
  std::string_view origin;  // the Origin header, empty when absent
  std::string_view host;    // the Host header
  bool has_cookie = false;
  bool tls = false;
  bool websocket = false;  // the handshake: checked whatever its method
};

// nullopt when allowed, else the sentence for a 403's detail.
std::optional<std::string> origin_refusal(const OriginRequest& request);

// DNS rebinding: a page of evil.example whose name is re-pointed at this server sends Host: evil.example and
// a matching Origin, which origin_refusal cannot tell from our own pages. So the Host of every request must
// name this server: an IP address literal (a rebound page always carries its own DNS name), "localhost", or
// one of the names given with --public-host. nullopt when allowed, else the detail of a 421.
std::optional<std::string> host_refusal(std::string_view host, std::span<const std::string> public_hosts);

}  // namespace fayin::http
