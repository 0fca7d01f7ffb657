fayin_add_test(api_tests SOURCES openapi_test.cpp report_html_test.cpp LIBS fayin_api nlohmann_json::nlohmann_json)
