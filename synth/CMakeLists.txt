# Ground-truth Lambertian scenes (issue 2 item 6, issue 5 item 1): one file per scene.
add_library(shadescan_synth
  surface.cpp
  shapes.cpp
  sphere_plate.cpp
  lettered_dome.cpp
  vase.cpp
  patches.cpp
  concave.cpp
  two_objects.cpp
  registry.cpp
  scene_files.cpp
)
target_include_directories(shadescan_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shadescan_synth PUBLIC shadescan_pipeline PRIVATE shadescan_warnings)
