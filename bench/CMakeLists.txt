find_package(benchmark REQUIRED)
# Timings live here, never in the tests: `shadescan_bench` prints a table per stage.
add_executable(shadescan_bench pipeline_bench.cpp)
target_link_libraries(shadescan_bench PRIVATE shadescan_pipeline shadescan_models shadescan_render
  shadescan_images shadescan_synth shadescan_base benchmark::benchmark shadescan_warnings)
