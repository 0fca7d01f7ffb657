find_package(ZLIB REQUIRED)  # mat_check_test.cpp deflates its compressed MAT elements
fayin_add_test(ema_tests
  SOURCES readers_test.cpp mat_check_test.cpp labels_test.cpp processing_test.cpp recordings_store_test.cpp ema_cli_test.cpp critical_sensors_test.cpp
  LIBS fayin_ema fayin_store fayin_synth ZLIB::ZLIB)
