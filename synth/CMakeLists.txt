# Ground-truth Lambertian scenes: one file per scene, and the files a scene is written to.
shadescan_library(shadescan_synth
  HEADERS scene.hpp surface.hpp shapes.hpp scene_files.hpp
  SOURCES surface.cpp shapes.cpp sphere_plate.cpp lettered_dome.cpp vase.cpp patches.cpp
          concave.cpp two_objects.cpp registry.cpp scene_files.cpp
  PUBLIC shadescan_base opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs)
