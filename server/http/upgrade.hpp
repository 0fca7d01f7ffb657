#pragma once
// The hand-over of a WebSocket upgrade request from the HTTP session to the WebSocket layer. Includes Beast:
// only ws/ and the server's own sources include it.
//
// The server takes a list of endpoints, matched by exact path (/api/v1/stream, /api/v1/rooms/live). When a GET
// to an endpoint's `path` is a WebSocket upgrade, the session stops its timers and calls `plain` (http://) or
// `tls` (https://, the TLS handshake already done) with the connection's stream (bound to the connection's
// thread's io_context) and the whole request; the WebSocket layer then accepts the handshake (websocket::stream::
// async_accept(request)), sets its own timeouts and its message limit (Limits::ws_message_bytes), and owns
// the connection from then on. An empty handler answers 404, as does an upgrade to any other path; a GET to
// an endpoint's `path` without an upgrade is 426.
//
// Counting: the HTTP layer stops counting the connection in Metrics::connections_open at the hand-over. The
// WebSocket layer counts its viewers in Metrics::viewers_open (stop() waits up to 1 s for it to reach 0 after
// the shutdown hooks) and, to make viewers count towards Limits::max_connections, increments
// connections_open on accept and decrements it when the socket closes. It must release every stream by the
// time Server::run() returns (the streams belong to the server's io_context).
#include <any>
#include <expected>
#include <functional>
#include <optional>
#include <string>

#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/ssl/ssl_stream.hpp>

#include "http/api.hpp"

namespace fayin::http {

using HttpRequest = boost::beast::http::request<boost::beast::http::string_body>;

struct WebSocketHandlers {
  std::string path = "/api/v1/stream";
  std::function<void(boost::beast::tcp_stream&&, HttpRequest&&)> plain;
  std::function<void(boost::beast::ssl_stream<boost::beast::tcp_stream>&&, HttpRequest&&)> tls;
  // Asked before the hand-over, after the Origin check: nullopt admits the viewer, a response refuses it
  // (written as a plain HTTP answer, e.g. 401 without a live session). Empty: every viewer is admitted.
  // Runs on the connection's thread; it must be quick.
  std::function<std::optional<ApiResponse>(const HttpRequest&)> admit;
  // Instead of admit and plain/tls, for a handler that needs what the check found (the room channel: the
  // handshake's identity, so that its session is looked up once): a response refuses the upgrade as admit's
  // does; a value is handed to plain_admitted / tls_admitted with the stream and the request.
  std::function<std::expected<std::any, ApiResponse>(const HttpRequest&)> admit_with;
  std::function<void(boost::beast::tcp_stream&&, HttpRequest&&, std::any)> plain_admitted;
  std::function<void(boost::beast::ssl_stream<boost::beast::tcp_stream>&&, HttpRequest&&, std::any)> tls_admitted;
};

}  // namespace fayin::http
