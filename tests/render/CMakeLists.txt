# LSAN_OPTIONS=detect_leaks=0: under the asan preset, Mesa's driver leaves 112 bytes in two callocs when a
# renderer's context ends, allocated inside the driver library that eglTerminate then unloads, so LeakSanitizer
# cannot name it and no suppression can match it (docs/reliability.md, "Sanitizers"). ASan and UBSan stay on;
# other builds ignore the variable.
fayin_add_test(render_tests
  SOURCES render_test.cpp cutaway_test.cpp sheet_label_test.cpp render_service_test.cpp render_cli_test.cpp legibility_test.cpp
  LIBS fayin_render fayin_stream fmt::fmt
  ENVIRONMENT LSAN_OPTIONS=detect_leaks=0)
