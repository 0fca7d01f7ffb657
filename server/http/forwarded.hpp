#pragma once
// The client's address behind a reverse proxy (deploy/nginx/fayin.conf, docs/operations.md). Every connection
// through the proxy comes from the proxy's address, so the per-address sign-in limit would count all clients
// together and the audit log would name the proxy. A peer given with `serve --trusted-proxy` is believed about
// the client: the last address of its X-Forwarded-For, which is the one the proxy itself appended (nginx's
// $proxy_add_x_forwarded_for; the entries before it are whatever the client sent, and are not believed). Any
// other peer's X-Forwarded-For is ignored. No Beast, no sockets.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace fayin::http {

// text as an IPv4 or IPv6 address in inet_ntop's form ("127.0.0.1", "2001:db8::1"); nullopt when it is none.
std::optional<std::string> canonical_address(std::string_view text);

// The address the request is from: peer, unless peer is one of trusted_proxies (canonical forms) and the last
// comma-separated entry of forwarded_for is an address; then that entry, canonical.
std::string client_address(std::string_view peer, std::string_view forwarded_for, std::span<const std::string> trusted_proxies);

}  // namespace fayin::http
