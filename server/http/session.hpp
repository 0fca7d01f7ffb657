#pragma once
// Starting a connection's session, for the listener: the Beast session code stays in http_session.cpp.
#include <memory>

#include <boost/asio/ip/tcp.hpp>

namespace fayin::http {

struct SharedState;

// Runs an HTTP session (TLS when state->tls is set) on the socket's thread (its io_context, run by that thread alone) until the connection closes
// or is handed to the WebSocket layer.
void run_session(boost::asio::ip::tcp::socket socket, const std::shared_ptr<SharedState>& state);

// Answers a connection over Limits::max_connections with 503 JSON and closes it (TLS: closes at once,
// since a plain-text answer would be noise to a TLS client).
void refuse_connection(boost::asio::ip::tcp::socket socket, const std::shared_ptr<SharedState>& state);

}  // namespace fayin::http
