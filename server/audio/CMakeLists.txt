# WAV files (audio/wav.hpp): the one RIFF/WAVE reader, for uploaded attempts (records/) and fayin's own files
# (speech/, cli/), and the writer of fayin's mono 16-bit audio. The standard library alone.
add_library(fayin_audio STATIC wav.cpp)
target_include_directories(fayin_audio PUBLIC "${PROJECT_SOURCE_DIR}/server")
