# Benchmarks print figures; tests never time anything. The benchmarks are built with FAYIN_BUILD_BENCH (the
# release preset); the soak, whose short run is a test, whenever the tests or the benchmarks are.
if(NOT TARGET Boost::headers)
  find_package(Boost 1.74 REQUIRED)
endif()
find_package(Threads REQUIRED)

if(FAYIN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(fayin_bench synth_bench.cpp)
  target_link_libraries(fayin_bench PRIVATE fayin_pipeline fayin_store benchmark::benchmark)

  # EMA import throughput on the long AG501 sweep in ../shared (skips with a message when it is absent).
  if(NOT DEFINED FAYIN_SHARED_DIR)
    set(FAYIN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared")
  endif()
  add_executable(fayin_ema_bench ema_bench.cpp)
  target_link_libraries(fayin_ema_bench PRIVATE fayin_ema fayin_store benchmark::benchmark)
  target_compile_definitions(fayin_ema_bench PRIVATE FAYIN_SHARED_DIR="${FAYIN_SHARED_DIR}" FAYIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # Deformation: bind time (default head, MakeHuman set from ../shared when present), frames/s and GB/s
  # beside a STREAM-style triad measured in the same run.
  add_executable(fayin_deform_bench deform_bench.cpp)
  target_link_libraries(fayin_deform_bench PRIVATE fayin_deform fayin_mesh fayin_pipeline fayin_store benchmark::benchmark)
  target_compile_definitions(fayin_deform_bench PRIVATE FAYIN_SHARED_DIR="${FAYIN_SHARED_DIR}" FAYIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Server-side rendering on headless EGL: renders/s at 640x480 per view, PNG encode alone, a contact sheet.
  add_executable(fayin_render_bench render_bench.cpp)
  target_link_libraries(fayin_render_bench PRIVATE fayin_render fayin_stream benchmark::benchmark)
  # Head generation time, printed once (no Google Benchmark needed).
  add_executable(mesh_bench mesh_bench.cpp)
  target_link_libraries(mesh_bench PRIVATE fayin_mesh fayin_store)

  # Streaming load: spawns `fayin serve` on loopback, first-frame latency of uncached clips, then N WebSocket
  # viewers of one cached clip (frames/s, lateness, bytes, server CPU/RSS, drops). Standalone; prints figures.
  add_executable(fayin_stream_bench stream_bench.cpp)
  target_link_libraries(fayin_stream_bench PRIVATE fayin_stream Boost::headers Threads::Threads fmt::fmt nlohmann_json::nlohmann_json)  # stream/wire.hpp: frames, bundles
  target_compile_definitions(fayin_stream_bench PRIVATE FAYIN_BINARY="$<TARGET_FILE:fayin>"
                             FAYIN_PEER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/peer/peer_server.mjs"
                             FAYIN_NODE_CLIENT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/peer/viewer_client.mjs")
  set_property(TARGET fayin_stream_bench APPEND PROPERTY LINK_DEPENDS "$<TARGET_FILE:fayin>")  # runs fayin: linked after it

  # Tele-rehab rooms: spawns `fayin serve`, R rooms x V viewers that each hold the room's live channel and a frame
  # stream and follow the owner's state (sync spread, state propagation, frames/s, server CPU/RSS). Prints figures.
  add_executable(fayin_room_bench room_bench.cpp)
  target_link_libraries(fayin_room_bench PRIVATE fayin_rooms Boost::headers Threads::Threads fmt::fmt nlohmann_json::nlohmann_json)
  target_compile_definitions(fayin_room_bench PRIVATE FAYIN_BINARY="$<TARGET_FILE:fayin>")
  set_property(TARGET fayin_room_bench APPEND PROPERTY LINK_DEPENDS "$<TARGET_FILE:fayin>")  # runs fayin: linked after it
endif()

# Soak (docs/reliability.md): spawns `fayin serve`, runs viewers, sign-ins and record writes together for --seconds,
# samples the server's RSS and descriptors every second; a table, a verdict (growth after warm-up, errors), a CSV and
# an SVG plot. The room and soak programs share bench_client.hpp (server, HTTP, WebSocket, /proc).
add_executable(fayin_soak soak.cpp)
target_link_libraries(fayin_soak PRIVATE Boost::headers Threads::Threads fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(fayin_soak PRIVATE FAYIN_BINARY="$<TARGET_FILE:fayin>")
target_include_directories(fayin_soak PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # support/test_bytes.hpp
set_property(TARGET fayin_soak APPEND PROPERTY LINK_DEPENDS "$<TARGET_FILE:fayin>")  # runs fayin: linked after it
# A 30 s run in ctest (label soak): judges only errors (0) and descriptor growth, never timing or RSS.
if(FAYIN_BUILD_TESTS)
  add_test(NAME soak_short COMMAND fayin_soak --seconds 30 --viewers 10 --ignore-rss
    --csv "${CMAKE_CURRENT_BINARY_DIR}/soak_short.csv" --svg "${CMAKE_CURRENT_BINARY_DIR}/soak_short.svg")
  set_tests_properties(soak_short PROPERTIES LABELS soak TIMEOUT 180)
endif()
