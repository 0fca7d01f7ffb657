fayin_add_test(text_tests
  SOURCES finals_test.cpp pinyin_test.cpp hanzi_test.cpp front_end_test.cpp library_test.cpp tone_marks_test.cpp
          field_text_test.cpp cedict_test.cpp pinyin_phrases_test.cpp
  LIBS fayin_text BZip2::BZip2)
