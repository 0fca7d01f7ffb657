#include "http/security_headers.hpp"

#include <algorithm>

namespace fayin::http {
namespace {

bool has_header(const ApiResponse& response, std::string_view name) {
  return std::ranges::any_of(response.headers, [name](const auto& header) {
    return std::ranges::equal(header.first, name, [](char a, char b) { return std::tolower(a) == std::tolower(b); });
  });
}

}  // namespace

std::string page_policy(std::string_view import_map_hash) {
  std::string policy = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'";
  if (!import_map_hash.empty()) policy += " " + std::string(import_map_hash);
  policy +=
      "; img-src 'self' data: blob:; media-src 'self' blob:; object-src 'none'; base-uri 'none'; frame-ancestors 'none'; "
      "form-action 'self'";
  return policy;
}

void add_security_headers(ApiResponse& response, std::string_view page_csp, bool tls) {
  response.headers.emplace_back("X-Content-Type-Options", "nosniff");
  response.headers.emplace_back("Referrer-Policy", "same-origin");
  if (tls) response.headers.emplace_back("Strict-Transport-Security", std::string(kStrictTransportSecurity));
  if (response.content_type.starts_with("text/html") && !has_header(response, "Content-Security-Policy"))
    response.headers.emplace_back("Content-Security-Policy", std::string(page_csp));
}

}  // namespace fayin::http
