fayin_add_test(speech_tests
  SOURCES align_test.cpp espeak_test.cpp
  LIBS fayin_speech)
