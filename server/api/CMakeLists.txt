# The JSON resources under /api/v1 and the OpenAPI document. No Beast: handlers see http/api.hpp values.
# The records routes are split by resource as server/records/ is (api/records_handlers.hpp).
add_library(fayin_api STATIC routes.cpp auth_routes.cpp records_routes.cpp records_handlers.cpp records_json.cpp children_routes.cpp
  error_record_routes.cpp attempt_routes.cpp analysis_routes.cpp assignment_routes.cpp drill_routes.cpp perception_routes.cpp room_routes.cpp
  render_routes.cpp report_routes.cpp report_html.cpp report_heatmap.cpp clip_lookup.cpp base64.cpp retention.cpp work_queue.cpp)
target_include_directories(fayin_api PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_api PUBLIC fayin_http_core fayin_stream fayin_store fayin_auth fayin_records fayin_perception fayin_rooms fayin_render PRIVATE fayin_report fayin_text nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
fayin_embed(fayin_api api_documents FILES "${CMAKE_CURRENT_SOURCE_DIR}/openapi.json")
