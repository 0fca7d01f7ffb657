# ccache as the compiler launcher of every preset, when it is installed (FAYIN_CCACHE=OFF turns it off).
# The cache lives outside the clone, in FAYIN_CCACHE_DIR (default ~/.cache/fayin-ccache), so it survives a
# fresh clone on the same machine. CCACHE_BASEDIR rewrites the clone's absolute paths relative to the build
# directory and CCACHE_NOHASHDIR leaves the working directory out of the hash (it differs only in -g1's debug
# info), so two clones in different folders share their objects. Tests get the clone's paths at run time from
# one small source (tests/support/paths.cpp), not as compile definitions of every test.
option(FAYIN_CCACHE "Use ccache as the compiler launcher when it is installed" ON)
if(NOT FAYIN_CCACHE)
  return()
endif()
find_program(FAYIN_CCACHE_PROGRAM ccache)
if(NOT FAYIN_CCACHE_PROGRAM)
  message(STATUS "ccache not found: compiling without a cache")
  return()
endif()
if(DEFINED ENV{FAYIN_CCACHE_DIR})
  set(fayin_ccache_dir "$ENV{FAYIN_CCACHE_DIR}")
elseif(DEFINED ENV{XDG_CACHE_HOME})
  set(fayin_ccache_dir "$ENV{XDG_CACHE_HOME}/fayin-ccache")
else()
  set(fayin_ccache_dir "$ENV{HOME}/.cache/fayin-ccache")
endif()
# The ci, asan and fuzz presets took 0.39 GB together (compressed, 2026-12-23); ccache evicts the oldest past this.
set(fayin_ccache_max_size "12G")
set(CMAKE_CXX_COMPILER_LAUNCHER
    "${CMAKE_COMMAND}" -E env "CCACHE_DIR=${fayin_ccache_dir}" "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}"
    "CCACHE_NOHASHDIR=1" "CCACHE_MAXSIZE=${fayin_ccache_max_size}" "${FAYIN_CCACHE_PROGRAM}")
message(STATUS "ccache: ${FAYIN_CCACHE_PROGRAM}, cache ${fayin_ccache_dir}")
