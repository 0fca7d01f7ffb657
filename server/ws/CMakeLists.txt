# WebSocket viewers of /api/v1/stream: playback control, pacing at the clip's rate x speed, a bounded send
# queue per viewer with the keyframe chain rule, lag cut-off; one clock per rate per network thread (frame_clock).
# Sees Beast (viewer_session.cpp only; frame_clock Asio).
add_library(fayin_ws STATIC frame_clock.cpp playback.cpp stream_hub.cpp viewer_session.cpp)
target_include_directories(fayin_ws PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_ws PUBLIC fayin_stream fayin_http PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
