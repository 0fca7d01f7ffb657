#pragma once
// Requests to the shared `fayin serve` of a test binary (shared_server()), as the records and attempts API tests
// make them: JSON by default, signed in by a session cookie when one is given.
#include <nlohmann/json.hpp>
#include <string>

#include "server_process.hpp"

namespace fayin::testing {

inline HttpResult call(const std::string& method, const std::string& target, const std::string& body = "", const std::string& cookie = "",
                       const std::string& content_type = "application/json") {
  return http_request(shared_server().port(), method, target, body, content_type, cookie.empty() ? Headers{} : session_headers(cookie));
}

inline nlohmann::json body_of(const HttpResult& r) { return nlohmann::json::parse(r.body, nullptr, false); }

}  // namespace fayin::testing
