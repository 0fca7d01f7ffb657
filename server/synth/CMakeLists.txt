# The articulatory model: sensors, speakers' targets, dominance (eqs. 1–3), blending (eq. 4), timing.
# Needs only the standard library, Eigen and the text front end's types.
add_library(fayin_synth STATIC
  sensors.cpp
  dominance.cpp
  synthesize.cpp
  speaker_table.cpp
  default_timing.cpp
  fitted.cpp)
target_include_directories(fayin_synth PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_synth PUBLIC Eigen3::Eigen fayin_text)
