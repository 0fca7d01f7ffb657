# Text -> syllables -> timeline (espeak-ng or the duration table) -> trajectories.
add_library(fayin_pipeline STATIC utterance.cpp)
target_include_directories(fayin_pipeline PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_pipeline PUBLIC fayin_text fayin_synth fayin_speech fayin_audio PRIVATE fmt::fmt)
