fayin_add_test(perception_tests SOURCES stats_test.cpp LIBS fayin_perception)
