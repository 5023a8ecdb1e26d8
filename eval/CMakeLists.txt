# The ground-truth benchmark (issue 5): metric, runner of every mode on every scene, reports.
add_library(shadescan_eval
  metrics.cpp
  runner.cpp
  report.cpp
  chart.cpp
)
target_include_directories(shadescan_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shadescan_eval PUBLIC shadescan_pipeline shadescan_synth
  PRIVATE opencv_imgproc opencv_imgcodecs shadescan_warnings)

