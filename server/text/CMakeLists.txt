add_library(fayin_text STATIC
  phoneme.cpp
  utf8.cpp
  text_error.cpp
  finals.cpp
  pinyin.cpp
  hanzi.cpp
  front_end.cpp
  library.cpp
  field_text.cpp
  tone_marks.cpp)
target_include_directories(fayin_text PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_text PRIVATE BZip2::BZip2)
