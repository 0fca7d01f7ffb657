# A real `fayin serve` on 127.0.0.1 with real HTTP and WebSocket clients.
find_package(Boost 1.74 REQUIRED)
fayin_add_test(server_test SOURCES server_test.cpp
  LIBS fayin_stream Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(auth_server_test SOURCES auth_test.cpp
  LIBS fayin_auth Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(records_api_test SOURCES records_api_test.cpp
  LIBS fayin_store Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(attempts_api_test SOURCES attempts_api_test.cpp
  LIBS Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(recording_clip_test SOURCES recording_clip_test.cpp
  LIBS fayin_stream fayin_ema Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(rooms_api_test SOURCES rooms_api_test.cpp
  LIBS Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(perception_api_test SOURCES perception_api_test.cpp
  LIBS fayin_store Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(render_api_test SOURCES render_api_test.cpp
  LIBS Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(session_end_test SOURCES session_end_test.cpp
  LIBS Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
fayin_add_test(typed_hanzi_api_test SOURCES typed_hanzi_api_test.cpp
  LIBS Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
