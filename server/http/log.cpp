#include "http/log.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <boost/asio/error.hpp>
#include <boost/asio/ssl/error.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/http/error.hpp>

#include <string>

namespace fayin::http {
namespace {

// A logged path is the client's text: cut it short and keep control characters out of the log line.
constexpr std::size_t kLoggedRouteChars = 200;

std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text.substr(0, kLoggedRouteChars)) out += (static_cast<unsigned char>(c) < 0x21 || c == 0x7f) ? '_' : c;
  return out;
}

bool is_expected_disconnect(const boost::system::error_code& ec) {
  namespace net = boost::asio;
  return ec == net::error::eof || ec == net::error::operation_aborted || ec == net::error::connection_reset ||
         ec == net::error::broken_pipe || ec == net::error::not_connected || ec == net::error::bad_descriptor ||
         ec == boost::beast::error::timeout || ec == boost::beast::http::error::end_of_stream ||
         ec == boost::beast::http::error::partial_message || ec == net::ssl::error::stream_truncated;
}

}  // namespace

std::shared_ptr<spdlog::logger> http_log() {
  // One logger for every Server in the process; the pattern gives ts and level as keys like the message.
  static const std::shared_ptr<spdlog::logger> logger = [] {
    auto made = std::make_shared<spdlog::logger>("fayin.http", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    made->set_pattern("ts=%Y-%m-%dT%H:%M:%S.%e%z level=%l %v");
    made->set_level(spdlog::level::info);
    return made;
  }();
  return logger;
}

void fail(const boost::system::error_code& ec, std::string_view what) {
  const auto level = is_expected_disconnect(ec) ? spdlog::level::debug : spdlog::level::info;
  http_log()->log(level, "event=io_error step=\"{}\" error=\"{}\"", what, ec.message());
}

void log_request(const RequestLog& entry) {
  http_log()->info("request id={} method={} route={} status={} duration_ms={:.3f} bytes={}", entry.request_id, printable(entry.method),
                   printable(entry.route), entry.status, entry.duration_ms, entry.bytes);
}

}  // namespace fayin::http
