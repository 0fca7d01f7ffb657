#pragma once
// The headers every response carries against sniffing, framing, leaking referrers and injected scripts. No Beast.
#include <string>
#include <string_view>

#include "http/api.hpp"

namespace fayin::http {

// A page may run scripts from the server only, plus the one inline import map by its hash (web/js/page_head.js),
// and compile WebAssembly (meshoptimizer's decoder); images from the server or data: (the empty icon, blob: for
// snapshots), audio from the server or blob:; no plugins, no <base>, no framing, forms post to the server only.
std::string page_policy(std::string_view import_map_hash);

// A document built on the server that runs nothing (the printable progress report): its inline stylesheet and
// style attributes and data: images only.
inline constexpr std::string_view kNoScriptPolicy =
    "default-src 'none'; style-src 'unsafe-inline'; img-src data:; frame-ancestors 'none'; base-uri 'none'; "
    "form-action 'none'";

// HSTS, sent only when fayin itself terminates TLS (behind nginx, nginx sends it): a year, subdomains too.
inline constexpr std::string_view kStrictTransportSecurity = "max-age=31536000; includeSubDomains";

// Adds X-Content-Type-Options: nosniff, Referrer-Policy: same-origin, Strict-Transport-Security when tls,
// and, to an HTML response that sets no Content-Security-Policy of its own, page_csp.
void add_security_headers(ApiResponse& response, std::string_view page_csp, bool tls);

}  // namespace fayin::http
