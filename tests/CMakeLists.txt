# Tests mirror server/. ../shared (EMA recordings, meshes, reference tables) is read at run time from
# FAYIN_SHARED_DIR; tests that need it skip with a message when it is absent.
set(FAYIN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the project")

# The support every test may use, compiled once: paths (the only source that knows the clone's folder, so
# that the test objects are the same in every clone), run_command, read_file, a temporary directory per test (TempDirTest)
# and a real `fayin serve` to talk to.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
add_library(fayin_test_support STATIC support/paths.cpp support/read_file.cpp support/run_command.cpp support/temp_dir.cpp server/server_process.cpp)
target_include_directories(fayin_test_support PUBLIC "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(fayin_test_support PRIVATE
  FAYIN_TEST_SHARED_DIR="${FAYIN_SHARED_DIR}"
  FAYIN_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FAYIN_TEST_BINARY="$<TARGET_FILE:fayin>")
target_link_libraries(fayin_test_support PUBLIC GTest::gtest Boost::headers nlohmann_json::nlohmann_json Threads::Threads)

# fayin_add_test(NAME SOURCES a.cpp ... LIBS lib ... [ENVIRONMENT VAR=value ...])
function(fayin_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} fayin_test_support GTest::gtest_main GTest::gmock)
  # The test runs fayin, so fayin is linked first; a dependency of the link step only (not add_dependencies,
  # which would hold every test's compiles back until the whole server is built).
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS "$<TARGET_FILE:fayin>")
  if(T_ENVIRONMENT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "${T_ENVIRONMENT}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

add_subdirectory(text)
add_subdirectory(synth)
add_subdirectory(ema)
add_subdirectory(mesh)
add_subdirectory(audio)
add_subdirectory(speech)
add_subdirectory(store)
add_subdirectory(auth)
add_subdirectory(records)
add_subdirectory(perception)
add_subdirectory(rooms)
add_subdirectory(deform)
add_subdirectory(cli)
add_subdirectory(http)
add_subdirectory(stream)
add_subdirectory(render)
add_subdirectory(api)
add_subdirectory(server)
add_subdirectory(reliability)
add_subdirectory(web)
add_subdirectory(deploy)
