# Tele-rehab rooms (docs/rooms.md). Two libraries, as http/ has:
#   fayin_rooms     the hub: rooms, invites, members, state, chat, presence, timers   (no Beast)
#   fayin_rooms_ws  the live channel's WebSocket session                               (Beast)
add_library(fayin_rooms STATIC room_state.cpp room_hub.cpp room_ticker.cpp)
target_include_directories(fayin_rooms PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_rooms PUBLIC fayin_auth fayin_http_core nlohmann_json::nlohmann_json PRIVATE spdlog::spdlog fmt::fmt)

add_library(fayin_rooms_ws STATIC room_session.cpp)
target_include_directories(fayin_rooms_ws PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_rooms_ws PUBLIC fayin_rooms fayin_http PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
