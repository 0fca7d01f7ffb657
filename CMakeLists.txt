cmake_minimum_required(VERSION 3.25)
project(fayin VERSION 0.1.0 DESCRIPTION "Mandarin articulatory animation for hearing-impaired children" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FAYIN_WERROR "Treat compiler warnings as errors" OFF)
option(FAYIN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FAYIN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FAYIN_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; the fuzz preset) and only what they need" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 at -O2 reports -Wrestrict on ordinary std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(FAYIN_WERROR)
  add_compile_options(-Werror)
endif()
# libstdc++ 12 offers <expected> only when __cpp_concepts >= 202002L, the value that promises conditionally
# trivial special members (P0848). Clang implements P0848 from 16 on but still reports 201907L, so it is told;
# clang 14 and 15 cannot compile libstdc++'s std::expected at all.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 16)
    message(FATAL_ERROR "clang ${CMAKE_CXX_COMPILER_VERSION} cannot compile libstdc++'s std::expected; use clang 16 or later")
  endif()
  add_compile_options(-U__cpp_concepts -D__cpp_concepts=202002L)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)

include(cmake/embed.cmake)
include(cmake/ccache.cmake)

if(FAYIN_FUZZ)
  # Only the libraries the harnesses link are built.
  add_subdirectory(server EXCLUDE_FROM_ALL)
  add_subdirectory(fuzz)
else()
  add_subdirectory(server)
endif()

if(FAYIN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# bench/ holds the Google Benchmark programs (FAYIN_BUILD_BENCH: the release preset) and the load tools the
# tests use too (the soak, whose short run is a test).
if(FAYIN_BUILD_BENCH OR FAYIN_BUILD_TESTS)
  add_subdirectory(bench)
endif()
