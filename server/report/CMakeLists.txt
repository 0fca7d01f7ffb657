# Reports of an utterance for people and programs: trajectories as CSV, JSON or an SVG plot. Shared by the
# command line and the server's API, so both say the same thing (and the same provenance note).
add_library(fayin_report STATIC trajectory_format.cpp svg.cpp)
target_include_directories(fayin_report PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_report PUBLIC fayin_pipeline fayin_synth nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
