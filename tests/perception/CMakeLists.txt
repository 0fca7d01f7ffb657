fayin_add_test(perception_tests SOURCES stats_test.cpp tests_test.cpp results_test.cpp typed_hanzi_test.cpp
  LIBS fayin_perception fayin_store fayin_text SQLite::SQLite3)
