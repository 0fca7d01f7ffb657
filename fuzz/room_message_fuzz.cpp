// The JSON text messages of a tele-rehab room's live channel (rooms/room_hub.cpp RoomHub::receive): one message per
// input line, each bounded by http::find_nesting_over at rooms' depth 4 and parsed without exceptions, as the hub
// does; control messages change a RoomState through rooms::apply_control at a clock that advances 40 ms a line,
// and every state is rendered (state_json) and quoted as ws::text_of sends it.
//
// Checked: a state that control messages made shows a frame of its first clip (0 <= frame < frames).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <nlohmann/json.hpp>

#include "http/json_body.hpp"
#include "rooms/room_hub.hpp"
#include "rooms/room_state.hpp"
#include "ws/messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using nlohmann::json;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  fayin::rooms::RoomState state;
  std::int64_t now_ms = 1'700'000'000'000;  // a Unix time in ms, as the hub's clock gives
  for (int line = 0; line < 64 && !rest.empty(); ++line, now_ms += 40) {
    const std::size_t end = rest.find('\n');
    const std::string_view text = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);

    json m;
    if (!fayin::http::find_nesting_over(text, fayin::rooms::kMaxMessageDepth)) m = json::parse(text, nullptr, false);
    if (m.is_discarded() || !m.is_object() || !m.contains("type") || !m["type"].is_string()) continue;
    const std::string type = m["type"];
    if (type == "ping" && m.contains("t")) (void)fayin::ws::text_of({{"type", "pong"}, {"t", m["t"]}, {"server_ms", now_ms}});
    if (type == "chat" && m.contains("text")) (void)fayin::ws::text_of({{"type", "chat"}, {"text", m["text"]}});
    if (type != "control") continue;
    if (auto applied = fayin::rooms::apply_control(state, m, now_ms); !applied) {
      (void)fayin::ws::text_of(fayin::ws::error_message("bad_message", applied.error()));
      continue;
    }
    (void)fayin::ws::text_of({{"type", "state"}, {"state", fayin::rooms::state_json(state)}, {"server_ms", now_ms}});
    if (!state.clips.empty()) {
      const std::int64_t frame = fayin::rooms::frame_at(state, now_ms + 1000);
      if (frame < 0 || frame >= state.clips.front().frames) {
        std::fprintf(stderr, "room_message_fuzz: frame %lld outside the clip's %lld frames\n", static_cast<long long>(frame),
                     static_cast<long long>(state.clips.front().frames));
        std::abort();
      }
    }
  }
  return 0;
}
