# The image -> mesh library: no daemon, device or config code in here.
add_library(shadescan_pipeline
  error.cpp
  params.cpp
  image_io.cpp
  outline.cpp
  vertices.cpp
  mesh_cgal.cpp
  intensity.cpp
  flat_regions.cpp
  cutting.cpp
  median_smooth.cpp
  materials.cpp
  albedo.cpp
  eikonal.cpp
  color_sfs.cpp
  tsai_shah.cpp
  modes.cpp
  reconstruct.cpp
  model.cpp
  model_io.cpp
  frame_memory.cpp
)
target_include_directories(shadescan_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shadescan_pipeline
  PUBLIC opencv_core opencv_imgproc opencv_imgcodecs OpenMeshCore
  PRIVATE CGAL::CGAL shadescan_warnings)
# OpenMesh's headers are not warning-clean under -Wpedantic: include them as system headers.
get_target_property(_om_inc OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
if(_om_inc)
  target_include_directories(shadescan_pipeline SYSTEM PUBLIC ${_om_inc})
endif()
