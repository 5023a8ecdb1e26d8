# The ground-truth benchmark: metric, runner of every mode on every scene, reports.
shadescan_library(shadescan_eval
  HEADERS metrics.hpp footprint.hpp scanned.hpp runner.hpp report.hpp chart.hpp
  SOURCES metrics.cpp footprint.cpp scanned.cpp runner.cpp report.cpp chart.cpp
  PUBLIC shadescan_pipeline shadescan_synth shadescan_base
  PRIVATE opencv_imgproc shadescan_models)
