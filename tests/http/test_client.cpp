#include "test_client.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <sys/socket.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

namespace fayin::http::testing {
namespace net = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kClientTimeout = 5s;
constexpr std::size_t kMaxResponseBytes = 64 * 1024 * 1024;

tcp::endpoint loopback(unsigned short port) { return {net::ip::make_address("127.0.0.1"), port}; }

std::chrono::milliseconds until(Clock::time_point deadline) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
}

// Runs the io_context until the operation started before it completes or kClientTimeout passes.
bool run_one(net::io_context& ioc, const bool& done) {
  ioc.restart();
  const auto deadline = Clock::now() + kClientTimeout;
  while (!done && Clock::now() < deadline) ioc.run_one_for(until(deadline));
  return done;
}

}  // namespace

std::string header(const Response& response, std::string_view name) {
  const auto value = response[beast::string_view(name.data(), name.size())];
  return std::string(value.data(), value.size());
}

RawClient::RawClient(unsigned short port) : socket_(ioc_) {
  boost::system::error_code ec;
  socket_.connect(loopback(port), ec);
  connected_ = !ec;
}

bool RawClient::send(std::string_view bytes) {
  boost::system::error_code ec;
  net::write(socket_, net::buffer(bytes.data(), bytes.size()), ec);
  return !ec;
}

bool RawClient::wait_readable(std::chrono::milliseconds timeout) {
  if (timeout.count() <= 0) return false;
  pollfd fd{.fd = socket_.native_handle(), .events = POLLIN, .revents = 0};
  return ::poll(&fd, 1, static_cast<int>(timeout.count())) > 0;
}

std::optional<Response> RawClient::read_response(std::chrono::milliseconds timeout, bool head) {
  bhttp::response_parser<bhttp::string_body> parser;
  parser.eager(true);
  parser.body_limit(kMaxResponseBytes);
  if (head) parser.skip(true);
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    while (!pending_.empty() && !parser.is_done()) {
      boost::system::error_code ec;
      const std::size_t used = parser.put(net::buffer(pending_), ec);
      if (ec && ec != bhttp::error::need_more) return std::nullopt;
      pending_.erase(0, used);
      if (used == 0) break;
    }
    if (parser.is_done()) return parser.release();
    if (!wait_readable(until(deadline))) return std::nullopt;
    char buffer[16 * 1024];
    const auto n = ::recv(socket_.native_handle(), buffer, sizeof buffer, 0);
    if (n > 0) {
      pending_.append(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {
      boost::system::error_code ec;
      if (!parser.is_header_done()) return std::nullopt;
      parser.put_eof(ec);
      if (!ec && parser.is_done()) return parser.release();
    }
    return std::nullopt;
  }
}

bool RawClient::closed_within(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (!wait_readable(until(deadline))) return false;
    char buffer[4096];
    const auto n = ::recv(socket_.native_handle(), buffer, sizeof buffer, 0);
    if (n <= 0) return true;
  }
}

std::optional<Response> request(unsigned short port, std::string_view method, std::string_view target, std::string_view extra_headers,
                                std::string_view body) {
  RawClient client(port);
  if (!client.connected()) return std::nullopt;
  std::string text = fmt::format("{} {} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n{}", method, target, extra_headers);
  if (!body.empty() || method == "POST") text += fmt::format("Content-Length: {}\r\n", body.size());
  text += "\r\n";
  text += body;
  if (!client.send(text)) return std::nullopt;
  return client.read_response(kClientTimeout, method == "HEAD");
}

std::optional<Response> https_get(unsigned short port, std::string_view target) {
  net::io_context ioc;
  net::ssl::context context(net::ssl::context::tls_client);
  context.set_verify_mode(net::ssl::verify_none);
  beast::ssl_stream<beast::tcp_stream> stream(ioc, context);
  boost::system::error_code ec;
  beast::get_lowest_layer(stream).socket().connect(loopback(port), ec);
  if (ec) return std::nullopt;
  beast::get_lowest_layer(stream).expires_after(kClientTimeout);

  bool done = false;
  stream.async_handshake(net::ssl::stream_base::client, [&](boost::system::error_code e) {
    ec = e;
    done = true;
  });
  if (!run_one(ioc, done) || ec) return std::nullopt;

  bhttp::request<bhttp::string_body> req{bhttp::verb::get, beast::string_view(target.data(), target.size()), 11};
  req.set(bhttp::field::host, "127.0.0.1");
  done = false;
  bhttp::async_write(stream, req, [&](boost::system::error_code e, std::size_t) {
    ec = e;
    done = true;
  });
  if (!run_one(ioc, done) || ec) return std::nullopt;

  beast::flat_buffer buffer;
  Response response;
  done = false;
  bhttp::async_read(stream, buffer, response, [&](boost::system::error_code e, std::size_t) {
    ec = e;
    done = true;
  });
  if (!run_one(ioc, done) || ec) return std::nullopt;
  return response;
}

namespace {

template <class WebSocket>
std::optional<std::string> echo_over(net::io_context& ioc, WebSocket& ws, std::string_view path, std::string_view text) {
  boost::system::error_code ec;
  bool done = false;
  ws.async_handshake("127.0.0.1", beast::string_view(path.data(), path.size()), [&](boost::system::error_code e) {
    ec = e;
    done = true;
  });
  if (!run_one(ioc, done) || ec) return std::nullopt;
  done = false;
  ws.text(true);
  ws.async_write(net::buffer(text.data(), text.size()), [&](boost::system::error_code e, std::size_t) {
    ec = e;
    done = true;
  });
  if (!run_one(ioc, done) || ec) return std::nullopt;
  beast::flat_buffer buffer;
  done = false;
  ws.async_read(buffer, [&](boost::system::error_code e, std::size_t) {
    ec = e;
    done = true;
  });
  if (!run_one(ioc, done) || ec) return std::nullopt;
  return beast::buffers_to_string(buffer.data());
}

}  // namespace

std::optional<std::string> websocket_echo(unsigned short port, std::string_view path, std::string_view text, bool tls) {
  net::io_context ioc;
  boost::system::error_code ec;
  if (!tls) {
    beast::websocket::stream<beast::tcp_stream> ws(ioc);
    beast::get_lowest_layer(ws).socket().connect(loopback(port), ec);
    if (ec) return std::nullopt;
    beast::get_lowest_layer(ws).expires_after(kClientTimeout);
    return echo_over(ioc, ws, path, text);
  }
  net::ssl::context context(net::ssl::context::tls_client);
  context.set_verify_mode(net::ssl::verify_none);
  beast::websocket::stream<beast::ssl_stream<beast::tcp_stream>> ws(ioc, context);
  beast::get_lowest_layer(ws).socket().connect(loopback(port), ec);
  if (ec) return std::nullopt;
  beast::get_lowest_layer(ws).expires_after(kClientTimeout);
  bool done = false;
  ws.next_layer().async_handshake(net::ssl::stream_base::client, [&](boost::system::error_code e) {
    ec = e;
    done = true;
  });
  if (!run_one(ioc, done) || ec) return std::nullopt;
  return echo_over(ioc, ws, path, text);
}

}  // namespace fayin::http::testing
