fayin_add_test(cli_tests
  SOURCES cli_test.cpp
  LIBS fayin_speech fayin_audio fayin_synth nlohmann_json::nlohmann_json)
