#pragma once
// Starts a viewer on a connection the HTTP session handed over with its upgrade request (http/upgrade.hpp):
// accepts the WebSocket handshake on /api/v1/stream and then plays clips as the viewer's control messages ask
// (docs/streaming.md). Includes Beast: only the server's wiring includes this.
#include <memory>

#include "http/upgrade.hpp"
#include "ws/stream_hub.hpp"

namespace fayin::ws {

// session: the sign-in session the handshake was admitted with, which StreamHub::check_sessions checks again.
void start_viewer(std::shared_ptr<StreamHub> hub, boost::beast::tcp_stream&& stream, http::HttpRequest&& request,
                  AdmittedSession session = {});
void start_viewer(std::shared_ptr<StreamHub> hub, boost::beast::ssl_stream<boost::beast::tcp_stream>&& stream, http::HttpRequest&& request,
                  AdmittedSession session = {});

// The handlers to give http::Server for the stream path: plain/tls for a server that admits every viewer, and
// plain_admitted/tls_admitted for one whose admit_with gives an AdmittedSession (in a std::any).
http::WebSocketHandlers websocket_handlers(std::shared_ptr<StreamHub> hub);

}  // namespace fayin::ws
