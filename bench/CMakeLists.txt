# Benchmarks print figures; tests never time anything.
add_executable(fayin_bench synth_bench.cpp)
target_link_libraries(fayin_bench PRIVATE fayin_pipeline fayin_store benchmark::benchmark)
