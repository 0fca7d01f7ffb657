# Tests mirror server/. ../shared (EMA recordings, meshes, reference tables) is read at run time from
# FAYIN_SHARED_DIR; tests that need it skip with a message when it is absent.
set(FAYIN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the project")

# fayin_add_test(NAME SOURCES a.cpp ... LIBS lib ...)
function(fayin_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${name} PRIVATE
    FAYIN_SHARED_DIR="${FAYIN_SHARED_DIR}"
    FAYIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FAYIN_BINARY="$<TARGET_FILE:fayin>")
  add_dependencies(${name} fayin)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(text)
add_subdirectory(synth)
add_subdirectory(ema)
add_subdirectory(mesh)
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
