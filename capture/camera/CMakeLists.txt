# Live camera sources (V4L2, libcamera). The daemon links this through shadescan_camera.
add_library(shadescan_camera
  frame_check.cpp
  frame_convert.cpp
  frame_delivery.cpp
  jpeg_huffman.cpp
  v4l2_formats.cpp
  v4l2_device.cpp
  v4l2_source.cpp
  camera_listing.cpp
  camera_manager.cpp
  libcamera_session.cpp
  libcamera_source.cpp
)
target_include_directories(shadescan_camera PUBLIC ${PROJECT_SOURCE_DIR})
# shadescan_capture: the Source interface's to_string and OwnedFd (capture/ adds this folder).
target_link_libraries(shadescan_camera
  PUBLIC shadescan_capture shadescan_pipeline ${OpenCV_LIBS}
  PRIVATE PkgConfig::LIBCAMERA shadescan_warnings)
