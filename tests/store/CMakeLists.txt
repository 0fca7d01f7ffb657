fayin_add_test(store_tests SOURCES store_test.cpp head_weights_test.cpp LIBS fayin_store SQLite::SQLite3)
