// HTTP/1.1 requests fed as a socket delivers them: Beast's request parser, configured by the same function every
// session uses (http/request_parser.hpp: the server's header and body limits), reads through Beast's own
// read_header / read from a stream that hands out the input in pieces whose sizes the fuzzer chooses, one request
// after another while the connection stays open, exactly as http_session.cpp reads (a Transfer-Encoding header
// ends the connection before any body is parsed). Each request that parses goes through what the session checks
// before routing: the target (http/target.hpp), the Host (host_refusal), the Origin (origin_refusal), the upgrade.
//
// Input: byte 0 & 15 = n, the next n bytes are read sizes (1-256, used in turn; n = 0: all at once), the rest is
// what the client sends.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <boost/asio/buffer.hpp>
#include <boost/asio/error.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "http/origin.hpp"
#include "http/request_parser.hpp"
#include "http/target.hpp"

namespace {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace net = boost::asio;

// A SyncReadStream over the input: each read_some returns at most the next read size, then EOF.
class PieceStream {
 public:
  PieceStream(std::string_view bytes, std::vector<std::size_t> sizes) : bytes_(bytes), sizes_(std::move(sizes)) {}

  template <class MutableBufferSequence>
  std::size_t read_some(const MutableBufferSequence& buffers, beast::error_code& ec) {
    ec = {};
    if (bytes_.empty()) {
      ec = net::error::eof;
      return 0;
    }
    std::size_t piece = bytes_.size();
    if (!sizes_.empty()) piece = std::min(piece, sizes_[next_++ % sizes_.size()]);
    const std::size_t n = net::buffer_copy(buffers, net::buffer(bytes_.data(), piece));
    bytes_.remove_prefix(n);
    return n;
  }
  template <class MutableBufferSequence>
  std::size_t read_some(const MutableBufferSequence& buffers) {
    beast::error_code ec;
    const std::size_t n = read_some(buffers, ec);
    if (ec) throw beast::system_error(ec);
    return n;
  }

 private:
  std::string_view bytes_;
  std::vector<std::size_t> sizes_;
  std::size_t next_ = 0;
};

std::string_view to_std(beast::string_view s) { return {s.data(), s.size()}; }

// What handle_request checks before the router, on a request the parser delivered.
void check(const bhttp::request<bhttp::string_body>& request) {
  static const std::vector<std::string> public_hosts = {"fayin.example.org"};
  (void)fayin::http::parse_target(to_std(request.target()));
  (void)fayin::http::host_refusal(to_std(request[bhttp::field::host]), public_hosts);
  const bool upgrade = beast::websocket::is_upgrade(request);
  const std::string method(to_std(request.method_string()));
  (void)fayin::http::origin_refusal({.method = method,
                                     .origin = to_std(request[bhttp::field::origin]),
                                     .host = to_std(request[bhttp::field::host]),
                                     .has_cookie = request.count(bhttp::field::cookie) > 0,
                                     .tls = false,
                                     .websocket = upgrade});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t pieces = std::min<std::size_t>(data[0] & 15, size - 1);
  std::vector<std::size_t> sizes;
  for (std::size_t i = 0; i < pieces; ++i) sizes.push_back(std::size_t{data[1 + i]} + 1);
  PieceStream stream(std::string_view(reinterpret_cast<const char*>(data) + 1 + pieces, size - 1 - pieces), sizes);

  static const fayin::http::Limits limits;  // the server's defaults: 8 KiB header, 1 MiB body
  beast::flat_buffer buffer;                // one per connection, kept across its requests
  for (int request = 0; request < 16; ++request) {
    fayin::http::RequestParser parser;
    fayin::http::configure_request_parser(parser, limits);
    beast::error_code ec;
    bhttp::read_header(stream, buffer, parser, ec);
    if (ec) return 0;                                              // 431, 400, or the client's EOF: closed
    if (fayin::http::refuses_transfer_encoding(parser)) return 0;  // 411 and closed, body unread
    if (!parser.is_done()) bhttp::read(stream, buffer, parser, ec);
    if (ec) return 0;  // 413, 400 or EOF: closed
    const bhttp::request<bhttp::string_body> message = parser.release();
    check(message);
    if (!message.keep_alive()) return 0;
  }
  return 0;
}
