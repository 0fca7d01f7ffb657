fayin_add_test(synth_tests
  SOURCES dominance_test.cpp synthesize_test.cpp default_timing_test.cpp speaker_table_test.cpp
  LIBS fayin_synth fayin_store fayin_text)
