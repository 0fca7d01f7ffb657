# EMA import: readers (Carstens AG500/AG501 .pos, EST track, MVIEW .mat, label files), the session
# manifest, head correction, static and key frames, and RMS evaluation (eq. 5).
# Needs the standard library, Eigen, fayin_synth, nlohmann-json (manifests), fmt, libmatio and zlib (.mat).
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(ZLIB REQUIRED)  # mat_check.cpp inflates compressed MAT elements before libmatio does
add_library(fayin_ema STATIC
  carstens_pos.cpp
  est_track.cpp
  labels.cpp
  raw_recording.cpp
  mat_check.cpp
  mview.cpp
  manifest.cpp
  head_correction.cpp
  recording.cpp
  critical_sensors.cpp
  evaluate.cpp)
target_include_directories(fayin_ema PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_ema PUBLIC fayin_synth Eigen3::Eigen PRIVATE PkgConfig::MATIO ZLIB::ZLIB nlohmann_json::nlohmann_json fmt::fmt)
fayin_embed(fayin_ema phone_set_files FILES
  "${PROJECT_SOURCE_DIR}/data/phone_sets/arpabet.tsv"
  "${PROJECT_SOURCE_DIR}/data/phone_sets/mocha.tsv")
