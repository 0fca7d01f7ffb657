fayin_add_test(stream_tests SOURCES stream_test.cpp streamed_clip_test.cpp frame_maker_test.cpp frame_clock_test.cpp LIBS fayin_stream fayin_ws)
