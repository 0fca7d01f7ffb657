#pragma once
// A JSON answer of the API's routes (routes.cpp, auth_routes.cpp).
#include <nlohmann/json.hpp>

#include "http/api.hpp"

namespace fayin::api {

inline http::ApiResponse json_response(int status, const nlohmann::json& body) {
  http::ApiResponse r;
  r.status = status;
  r.body = body.dump();
  return r;
}

}  // namespace fayin::api
