# capture: frame sources. Replay (the file-backed fake camera) and the watch folder here; live
# cameras in camera/ (shadescan_camera). Decodes through io's images, never links the pipeline.
shadescan_library(shadescan_capture
  HEADERS frame.hpp source.hpp latest_slot.hpp camera_options.hpp content_key.hpp
          replay_source.hpp watch_source.hpp
  SOURCES source.cpp content_key.cpp replay_source.cpp watch_source.cpp
  PUBLIC shadescan_base opencv_core
  PRIVATE shadescan_images opencv_videoio)
add_subdirectory(camera)
