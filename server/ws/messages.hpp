#pragma once
// The JSON text messages both live channels send (ws/viewer_session.cpp, rooms/): a message as shared text and
// the `error` reply. Header-only, no Beast.
#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace fayin::ws {

// Replies quote what a client sent (a chat text, a clip id), which may be cut mid-character: invalid UTF-8 is
// replaced, never thrown.
inline std::shared_ptr<const std::string> text_of(const nlohmann::json& j) {
  return std::make_shared<const std::string>(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

// {"type":"error","error":CODE,"detail":"..."}: a message the server cannot follow; the connection stays open.
inline nlohmann::json error_message(std::string_view error, std::string_view detail) {
  return {{"type", "error"}, {"error", error}, {"detail", detail}};
}

}  // namespace fayin::ws
