#pragma once
// What a route handler sees and returns: plain values, no Beast, so resource handlers (server/api) compile
// without the networking headers. The session (server.cpp) turns a Beast request into an ApiRequest and an
// ApiResponse back into a Beast response.
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fayin::http {

struct ApiRequest {
  std::string method;                         // "GET", "POST", ...
  std::string path;                           // percent-decoded, without the query: "/api/v1/clips/ab12"
  std::map<std::string, std::string> query;   // percent-decoded query parameters
  std::map<std::string, std::string> params;  // route parameters: {"id": "ab12"}
  std::string content_type;                   // the Content-Type header, as sent
  std::string body;
  std::string request_id;  // also sent back as X-Request-Id
  // For sign-in and its checks (server/api/auth_routes.cpp): the headers as sent, empty when absent.
  std::string cookie;          // Cookie
  std::string origin;          // Origin: browsers send it on every POST, PUT, PATCH, DELETE
  std::string host;            // Host
  std::string remote_address;  // the peer's IP address, "127.0.0.1"
  bool tls = false;            // the connection is HTTPS
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // extra headers: Cache-Control, Location, ...
};

// {"error": error, "detail": detail} with the status; error is a short lower-case code ("not_found"),
// detail a sentence naming the input and what is wrong.
ApiResponse error_response(int status, std::string_view error, std::string_view detail);

// Completes a request. Call it exactly once, from any thread: the session posts the response to its thread.
using Respond = std::function<void(ApiResponse)>;
using Handler = std::function<void(const ApiRequest&, Respond)>;

}  // namespace fayin::http
