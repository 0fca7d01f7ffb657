# speech: espeak-ng audio and phoneme events, alignment of the events to the text's phonemes. The audio is
# audio::Audio (audio/wav.hpp). Only this library sees libespeak-ng.
add_library(fayin_speech STATIC
  align.cpp
  espeak.cpp
  espeak_mnemonics.cpp)
target_include_directories(fayin_speech PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_speech
  PUBLIC fayin_synth fayin_text fayin_audio
  PRIVATE PkgConfig::ESPEAK_NG)
