# Software pictures of models: z-buffered triangles with vertex colours.
shadescan_library(shadescan_render
  HEADERS render.hpp
  SOURCES render.cpp
  PUBLIC shadescan_models shadescan_base opencv_core
  PRIVATE opencv_imgproc)
