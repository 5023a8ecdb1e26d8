find_package(benchmark REQUIRED)
# Timings live here, never in the tests: `shadescan_bench` prints a table per stage.
add_executable(shadescan_bench pipeline_bench.cpp)
target_link_libraries(shadescan_bench PRIVATE shadescan_pipeline shadescan_synth
  benchmark::benchmark shadescan_warnings)
