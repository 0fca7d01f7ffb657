add_library(fayin_synth STATIC
  sensors.cpp)
target_include_directories(fayin_synth PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_synth PUBLIC Eigen3::Eigen)
