# The SQLite store: connection, migrations (schema/*.sql compiled in), speakers and their targets, recordings,
# the cached head weights.
add_library(fayin_store STATIC
  database.cpp
  migrations.cpp
  speakers.cpp
  default_speaker.cpp
  recordings.cpp
  head_weights.cpp)
target_include_directories(fayin_store PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_store PUBLIC fayin_synth fayin_text fayin_ema SQLite::SQLite3)
file(GLOB FAYIN_MIGRATIONS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/schema/[0-9][0-9][0-9]_*.sql")
list(SORT FAYIN_MIGRATIONS)
fayin_embed(fayin_store schema_migrations FILES ${FAYIN_MIGRATIONS})
fayin_embed(fayin_store default_speaker_files FILES
  "${PROJECT_SOURCE_DIR}/data/default_speaker/targets.tsv"
  "${PROJECT_SOURCE_DIR}/data/default_speaker/SOURCES.md"
  "${PROJECT_SOURCE_DIR}/data/default_speaker/jaw.tsv")
