# Software pictures of models (issue 5 item 6): z-buffered triangles with vertex colours.
add_library(shadescan_render render.cpp png_file.cpp)
target_include_directories(shadescan_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shadescan_render PUBLIC shadescan_pipeline PRIVATE opencv_imgcodecs
  shadescan_warnings)

