#pragma once
// Clients for the server tests, each with a bounded wait so a broken server fails a test instead of hanging
// it. RawClient writes exact bytes (malformed input, split chunks, slowloris); the others speak TLS and
// WebSocket through Beast.
#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>

namespace fayin::http::testing {

using Response = boost::beast::http::response<boost::beast::http::string_body>;
using namespace std::chrono_literals;

// A header value as std::string ("" when absent).
std::string header(const Response& response, std::string_view name);

class RawClient {
 public:
  explicit RawClient(unsigned short port);
  bool connected() const { return connected_; }
  // False once the server has closed or reset the connection.
  bool send(std::string_view bytes);
  // The next response, or nullopt when the connection closes or nothing complete arrives within timeout.
  // head: the response is to a HEAD request (its Content-Length has no body behind it).
  std::optional<Response> read_response(std::chrono::milliseconds timeout = 5s, bool head = false);
  // True when the server closes (EOF or reset) within timeout; bytes received meanwhile are discarded.
  bool closed_within(std::chrono::milliseconds timeout);

 private:
  bool wait_readable(std::chrono::milliseconds timeout);

  boost::asio::io_context ioc_;
  boost::asio::ip::tcp::socket socket_;
  bool connected_ = false;
  std::string pending_;
};

// One request on a new connection: "GET /x HTTP/1.1" with Host and Connection: close, plus extra header lines
// ("If-None-Match: ...\r\n").
std::optional<Response> request(unsigned short port, std::string_view method, std::string_view target, std::string_view extra_headers = "",
                                std::string_view body = "");

// GET over TLS (the certificate is not verified: it is the test's own self-signed one).
std::optional<Response> https_get(unsigned short port, std::string_view target);

// Opens a WebSocket (ws:// or wss://), sends text, and returns the first message received back.
std::optional<std::string> websocket_echo(unsigned short port, std::string_view path, std::string_view text, bool tls);

}  // namespace fayin::http::testing
