# Therapy records: children, their teachers and consent (records.cpp), error records with attempt audio
# (error_records.cpp; the WAV check is audio/wav.hpp's), a child's spoken attempts (attempts.cpp), drills, assignments and plays (drills.cpp), and the paper's §2 analysis of the
# records (analysis.cpp).
# docs/records.md. No Beast and no libsodium in its headers.
add_library(fayin_records STATIC
  records_internal.cpp
  records.cpp
  error_records.cpp
  attempts.cpp
  drills.cpp
  analysis.cpp)
target_include_directories(fayin_records PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_records PUBLIC fayin_store PRIVATE fayin_auth fayin_text fayin_audio)
