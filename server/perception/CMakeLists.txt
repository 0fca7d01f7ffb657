# The perception tests of the paper's §5 (issue 8): their statistics and the seeded order of a rater's trials
# (stats.cpp, the standard library alone), the tests, raters and answers in the store (tests.cpp) and their
# results and CSV exports (results.cpp). docs/perception.md.
add_library(fayin_perception STATIC stats.cpp tests.cpp results.cpp)
target_include_directories(fayin_perception PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_perception PUBLIC fayin_store PRIVATE fayin_text)
