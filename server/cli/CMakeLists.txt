# The subcommands of `fayin`. Only this library sees CLI11.
add_library(fayin_cli STATIC
  app.cpp
  synth_command.cpp
  say_command.cpp
  parse_command.cpp
  trajectory_format.cpp)
target_include_directories(fayin_cli PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_cli PUBLIC fayin_pipeline fayin_store PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
