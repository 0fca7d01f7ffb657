#pragma once
// The live channel of a room, ws://HOST/api/v1/rooms/live?room=ID (docs/rooms.md): accepts the WebSocket
// handshake the HTTP session handed over (http/upgrade.hpp), joins the hub with the identity the server
// resolved from the handshake's cookie, and relays text messages both ways. Includes Beast: only the server's
// wiring includes this.
#include <chrono>
#include <cstddef>
#include <expected>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>

#include "http/metrics.hpp"
#include "http/upgrade.hpp"
#include "rooms/room_hub.hpp"

namespace fayin::rooms {

inline constexpr std::string_view kLivePath = "/api/v1/rooms/live";

struct ChannelLimits {
  std::size_t message_bytes = 16 * 1024;  // a client's largest message (a chat of 500 characters is < 2 KiB); over: 1009
  std::size_t max_queued = 256;           // messages waiting to be written; one more closes the member (1008)
  std::chrono::seconds handshake_timeout{10};
  std::chrono::seconds idle_timeout{60};  // nothing received, pings included
};

// The session of a handshake, from its Cookie: the identity, or the answer that refuses the upgrade (401 without a
// live session). One lookup: the handlers' admit_with runs it and hands its identity to the session.
using Identify = std::function<std::expected<Identity, http::ApiResponse>(const http::HttpRequest&)>;

// The handlers to give http::Server for kLivePath.
http::WebSocketHandlers room_websocket_handlers(std::shared_ptr<RoomHub> hub, http::Metrics& metrics, ChannelLimits limits,
                                                Identify identify);

}  // namespace fayin::rooms
