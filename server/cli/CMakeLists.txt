# The subcommands of `fayin`. Only this library sees CLI11.
add_library(fayin_cli STATIC
  app.cpp
  synth_command.cpp
  say_command.cpp
  parse_command.cpp
  head_command.cpp
  import_command.cpp
  eval_command.cpp
  deform_command.cpp
  serve_command.cpp
  user_command.cpp
  render_command.cpp
  legibility_command.cpp
  backup_command.cpp
  restore_command.cpp
  store_file.cpp
  bind_progress.cpp
  synthesized_text.cpp)
target_include_directories(fayin_cli PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_cli PUBLIC fayin_report fayin_pipeline fayin_store fayin_mesh fayin_ema fayin_deform fayin_render fayin_api fayin_ws fayin_rooms_ws fayin_http fayin_auth PRIVATE fayin_audio CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
fayin_embed(fayin_cli head_manifests FILES "${PROJECT_SOURCE_DIR}/data/heads/makehuman.json")
