#pragma once
// The cameras this machine has, for `shadescan devices`: V4L2 capture nodes with their formats
// and sizes, and the cameras libcamera can drive.

#include <string>
#include <vector>

#include "capture/camera/v4l2_formats.hpp"

namespace shadescan {

struct V4l2Listing {
  std::string path;
  V4l2Identity identity;
  std::vector<V4l2Format> formats;
};

// A pixel format libcamera offers for a camera's stream, with the sizes it lists for it.
struct LibcameraFormat {
  std::string pixel_format;  // libcamera's name, e.g. "YUYV", "MJPEG"
  std::vector<FrameSize> sizes;
};

struct LibcameraListing {
  std::string id;
  std::string model;  // empty when the camera does not say
  std::vector<LibcameraFormat> formats;
};

struct CameraListing {
  std::vector<V4l2Listing> v4l2;      // capture-capable nodes only
  std::vector<std::string> unusable;  // "path: reason" for nodes that failed or cannot capture
  std::vector<LibcameraListing> libcamera;  // every camera libcamera found
  std::string libcamera_error;              // empty when libcamera could be asked
};

// /dev/video* in numeric order, then $FAKEV4L2_DEVICE when set (the test fake device).
std::vector<std::string> v4l2_node_paths();

CameraListing list_cameras();

}  // namespace shadescan
