# libFuzzer harnesses (docs/reliability.md, "Fuzzing"): one per file reader or parser, fuzz/<name>_fuzz.cpp, each
# linked with -fsanitize=fuzzer and the library it exercises. Built only with FAYIN_FUZZ (the fuzz preset, clang
# with ASan + UBSan); fuzz/run.sh builds and runs them over a copy of fuzz/corpus/<name>.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FAYIN_FUZZ needs clang (libFuzzer); use the fuzz preset")
endif()

find_package(meshoptimizer REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

# fayin_fuzz(NAME LIBS...): the executable NAME_fuzz from NAME_fuzz.cpp.
function(fayin_fuzz name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_include_directories(${name}_fuzz PRIVATE "${PROJECT_SOURCE_DIR}/server")
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endfunction()

fayin_fuzz(pos fayin_ema)
fayin_fuzz(est fayin_ema)
fayin_fuzz(mview fayin_ema)
fayin_fuzz(labels fayin_ema)
fayin_fuzz(ema_manifest fayin_ema)
fayin_fuzz(obj fayin_mesh)
fayin_fuzz(glb fayin_mesh)
fayin_fuzz(head_manifest fayin_mesh fayin_store)
fayin_fuzz(text fayin_text)
fayin_fuzz(cedict fayin_text)
fayin_fuzz(phrases fayin_text)
fayin_fuzz(wav fayin_audio)
fayin_fuzz(json_body fayin_http_core nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog SQLite::SQLite3)
fayin_fuzz(http_request fayin_http Boost::headers)
# The room state and the frame wire format are compiled in directly: their libraries (fayin_rooms, fayin_stream)
# bring the store, auth, deformation (CGAL) and speech, none of which these parsers touch.
fayin_fuzz(room_message fayin_http_core nlohmann_json::nlohmann_json fmt::fmt)
target_sources(room_message_fuzz PRIVATE "${PROJECT_SOURCE_DIR}/server/rooms/room_state.cpp")
# frame_codec.hpp reads the stream layout (head_model.hpp: Eigen and the deformation's headers, no library code).
fayin_fuzz(frame meshoptimizer::meshoptimizer Eigen3::Eigen)
target_sources(frame_fuzz PRIVATE "${PROJECT_SOURCE_DIR}/server/stream/wire.cpp" "${PROJECT_SOURCE_DIR}/server/stream/frame_codec.cpp")

# Seed inputs written by the project's own writers (fuzz/make_seeds.cpp): run it to refresh fuzz/corpus.
add_executable(fuzz_make_seeds make_seeds.cpp "${PROJECT_SOURCE_DIR}/server/stream/wire.cpp"
  "${PROJECT_SOURCE_DIR}/server/stream/frame_codec.cpp")
target_include_directories(fuzz_make_seeds PRIVATE "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fuzz_make_seeds PRIVATE fayin_ema fayin_mesh fayin_audio meshoptimizer::meshoptimizer PkgConfig::MATIO)
