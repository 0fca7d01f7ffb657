fayin_add_test(render_tests
  SOURCES render_test.cpp render_service_test.cpp render_cli_test.cpp ../support/run_command.cpp
  LIBS fayin_render fayin_stream fmt::fmt)
