fayin_add_test(records_tests
  SOURCES records_test.cpp wav_test.cpp analysis_test.cpp attempts_test.cpp typed_hanzi_test.cpp
  LIBS fayin_records fayin_auth fayin_store fayin_text SQLite::SQLite3)
