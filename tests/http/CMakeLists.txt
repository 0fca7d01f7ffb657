# http_core_tests: router, JSON bodies, targets, static files, MIME (no sockets).
# http_server_tests: a real Server on 127.0.0.1 port 0, driven by raw sockets and Beast clients.
fayin_add_test(http_core_tests
  SOURCES router_test.cpp json_body_test.cpp target_test.cpp static_files_test.cpp origin_test.cpp forwarded_test.cpp
  LIBS fayin_http nlohmann_json::nlohmann_json)
fayin_add_test(http_server_tests
  SOURCES server_test.cpp server_fixture.cpp test_client.cpp
  LIBS fayin_http nlohmann_json::nlohmann_json)
