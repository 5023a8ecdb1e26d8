# Live camera sources (V4L2, libcamera). Linked by the daemon and by the CLI's `devices`.
shadescan_library(shadescan_camera
  HEADERS camera_listing.hpp camera_manager.hpp camera_sources.hpp frame_check.hpp
          frame_convert.hpp frame_delivery.hpp jpeg_huffman.hpp libcamera_session.hpp
          raw_frame.hpp v4l2_device.hpp v4l2_formats.hpp
  SOURCES frame_check.cpp frame_convert.cpp frame_delivery.cpp jpeg_huffman.cpp v4l2_formats.cpp
          v4l2_device.cpp v4l2_source.cpp camera_listing.cpp camera_manager.cpp
          libcamera_session.cpp libcamera_source.cpp
  PUBLIC shadescan_capture shadescan_base opencv_core
  PRIVATE shadescan_images PkgConfig::LIBCAMERA opencv_imgproc)
