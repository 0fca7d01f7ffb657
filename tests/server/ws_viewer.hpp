#pragma once
// A WebSocket viewer of a test server's frame stream (a signed-in browser's handshake, reads that time out so
// that a test never hangs) and a whole play of a clip; shared by the server tests.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server_process.hpp"

namespace fayin::testing {

// A WebSocket viewer with a receive timeout, so that a test never hangs.
class Viewer {
 public:
  // The handshake carries session's Cookie and this server's Origin, as a signed-in browser's does; target is the
  // endpoint (a room's live channel: "/api/v1/rooms/live?room=ID"). A refused handshake throws.
  explicit Viewer(unsigned short port, const std::string& session, int receive_buffer = 0, const std::string& target = "/api/v1/stream")
      : ws_(io_) {
    boost::asio::ip::tcp::socket& s = ws_.next_layer();
    s.open(boost::asio::ip::tcp::v4());
    if (receive_buffer > 0) setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    s.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
    ws_.set_option(boost::beast::websocket::stream_base::decorator([session](boost::beast::websocket::request_type& req) {
      for (const auto& [name, value] : session_headers(session)) req.set(name, value);
    }));
    ws_.handshake("127.0.0.1", target);
  }
  void send(const nlohmann::json& j) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(j.dump()));
  }
  // The next message; binary tells which kind it was. Empty with ec set on error (close, or
  // net::error::timed_out after timeout: a test never hangs).
  std::string read(bool& binary, boost::beast::error_code& ec, std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    boost::beast::flat_buffer b;
    bool done = false;
    ws_.async_read(b, [&](boost::beast::error_code e, std::size_t) {
      ec = e;
      done = true;
    });
    io_.restart();
    io_.run_for(timeout);
    if (!done) {
      ws_.next_layer().cancel();
      io_.restart();
      io_.run();
      ec = boost::asio::error::timed_out;
      return {};
    }
    binary = ws_.got_binary();
    return boost::beast::buffers_to_string(b.data());
  }
  nlohmann::json read_text() {
    for (;;) {
      bool binary = false;
      boost::beast::error_code ec;
      std::string m = read(binary, ec);
      if (ec) return {{"type", "read_error"}, {"detail", ec.message()}};
      if (!binary) return nlohmann::json::parse(m);
    }
  }
  boost::beast::websocket::stream<boost::asio::ip::tcp::socket>& ws() { return ws_; }

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::asio::ip::tcp::socket> ws_;
};

// Every binary message of one play until "ended".
inline std::vector<std::string> play_all(Viewer& v, const std::string& clip, double speed) {
  v.send({{"type", "play"}, {"clip", clip}, {"speed", speed}});
  std::vector<std::string> frames;
  for (;;) {
    bool binary = false;
    boost::beast::error_code ec;
    std::string m = v.read(binary, ec);
    if (ec) {
      ADD_FAILURE() << "stream read: " << ec.message();
      break;
    }
    if (binary) {
      frames.push_back(std::move(m));
      continue;
    }
    const nlohmann::json j = nlohmann::json::parse(m);
    if (j["type"] == "ended") break;
    EXPECT_NE(j["type"], "error") << m;
  }
  return frames;
}

}  // namespace fayin::testing
