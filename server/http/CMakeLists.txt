# HTTP transport. Two libraries so resource handlers (api/) compile without Beast:
#   fayin_http_core  request/response values, router, JSON bodies, metrics, origin and client-address rules   (nlohmann-json, fmt)
#   fayin_http       the Beast/Asio server: listener, sessions, TLS, static files, logs
# GLOBAL: ws/, api/ and tests/ link these imported targets from sibling directories.
find_package(Boost 1.74 REQUIRED GLOBAL)
find_package(OpenSSL REQUIRED GLOBAL)
find_package(Threads REQUIRED GLOBAL)
find_package(spdlog REQUIRED GLOBAL)

add_library(fayin_http_core STATIC api.cpp router.cpp json_body.cpp metrics.cpp origin.cpp forwarded.cpp security_headers.cpp)
target_include_directories(fayin_http_core PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_http_core PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

add_library(fayin_http STATIC
  server.cpp
  listener.cpp
  http_session.cpp
  target.cpp
  static_files.cpp
  web_files.cpp
  mime.cpp
  log.cpp)
target_include_directories(fayin_http PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_http
  PUBLIC fayin_http_core Boost::headers OpenSSL::SSL Threads::Threads
  PRIVATE spdlog::spdlog fmt::fmt)
# Asio without its deprecated interfaces; PUBLIC so every includer of upgrade.hpp sees the same Asio.
# spdlog uses the external fmt (Debian's libspdlog-dev is built that way) via spdlog::spdlog's definitions.
target_compile_definitions(fayin_http PUBLIC BOOST_ASIO_NO_DEPRECATED)
