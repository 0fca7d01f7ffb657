# The perception tests of the paper's §5 (issue 8): their statistics and the seeded order of a rater's trials.
add_library(fayin_perception STATIC stats.cpp)
target_include_directories(fayin_perception PUBLIC "${PROJECT_SOURCE_DIR}/server")
