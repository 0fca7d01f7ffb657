#pragma once
// The server's logs: spdlog to stderr, one key=value line per request. Never bodies, query strings or
// headers: the project handles children's health data.
#include <memory>
#include <string_view>

#include <spdlog/logger.h>
#include <boost/system/error_code.hpp>

namespace fayin::http {

std::shared_ptr<spdlog::logger> http_log();

// Reports a failed async step: disconnects, timeouts and cancellations are expected and go to debug,
// anything else to info. `what` names the step ("read header").
void fail(const boost::system::error_code& ec, std::string_view what);

struct RequestLog {
  std::string_view request_id;
  std::string_view method;
  std::string_view route;  // the route's pattern, or the decoded path without the query
  int status = 0;
  double duration_ms = 0;
  std::size_t bytes = 0;  // response bytes written
};

void log_request(const RequestLog& entry);

}  // namespace fayin::http
