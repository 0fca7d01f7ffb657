fayin_add_test(stream_tests SOURCES stream_test.cpp still_vertices_test.cpp frame_clock_test.cpp LIBS fayin_stream fayin_ws)
