#include "http/api.hpp"

#include <nlohmann/json.hpp>

namespace fayin::http {

ApiResponse error_response(int status, std::string_view error, std::string_view detail) {
  // dump() with error_handler replace: a detail that quotes a client's bytes must not make the error path throw.
  const nlohmann::json body = {{"error", error}, {"detail", detail}};
  return ApiResponse{.status = status,
                     .content_type = "application/json",
                     .body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                     .headers = {}};
}

}  // namespace fayin::http
