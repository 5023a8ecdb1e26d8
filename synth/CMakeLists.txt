# Ground-truth Lambertian scenes: one file per scene, the files a scene is written to, and the
# kiosk camera's picture of a scene.
shadescan_library(shadescan_synth
  HEADERS scene.hpp surface.hpp shapes.hpp scene_files.hpp capture.hpp mesh_scene.hpp
  SOURCES surface.cpp shapes.cpp sphere_plate.cpp lettered_dome.cpp vase.cpp patches.cpp two_colour_dome.cpp
          concave.cpp two_objects.cpp registry.cpp scene_files.cpp capture.cpp mesh_scene.cpp
  PUBLIC shadescan_base opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs)
