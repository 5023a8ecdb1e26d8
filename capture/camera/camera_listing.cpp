#include "capture/camera/camera_listing.hpp"

#include <fcntl.h>

#include <libcamera/camera.h>
#include <libcamera/property_ids.h>
#include <libcamera/stream.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "base/error.hpp"
#include "base/owned_fd.hpp"
#include "capture/camera/camera_manager.hpp"

namespace shadescan {
namespace {

int node_number(const std::string& name) {
  const std::string digits = name.substr(std::string{"video"}.size());
  return digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)
             ? -1
             : std::atoi(digits.c_str());
}

// The formats of the stream a viewfinder would get: what the daemon's source can ask for.
// generateConfiguration needs no acquire(), so a camera in use elsewhere is listed too.
LibcameraListing describe(libcamera::Camera& camera) {
  LibcameraListing listing{camera.id(), {}, {}};
  if (const auto model = camera.properties().get(libcamera::properties::Model)) {
    listing.model = *model;
  }
  const std::unique_ptr<libcamera::CameraConfiguration> config =
      camera.generateConfiguration({libcamera::StreamRole::Viewfinder});
  if (!config || config->empty()) return listing;
  const libcamera::StreamFormats& formats = config->at(0).formats();
  for (const libcamera::PixelFormat& pixel_format : formats.pixelformats()) {
    LibcameraFormat format{pixel_format.toString(), {}};
    for (const libcamera::Size& size : formats.sizes(pixel_format)) {
      format.sizes.push_back({static_cast<int>(size.width), static_cast<int>(size.height)});
    }
    listing.formats.push_back(std::move(format));
  }
  return listing;
}

}  // namespace

std::vector<std::string> v4l2_node_paths() {
  std::vector<std::pair<int, std::string>> nodes;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("video", 0) == 0 && node_number(name) >= 0) {
      nodes.emplace_back(node_number(name), entry.path().string());
    }
  }
  std::sort(nodes.begin(), nodes.end());
  std::vector<std::string> paths;
  for (auto& node : nodes) paths.push_back(std::move(node.second));
  if (const char* fake = std::getenv("FAKEV4L2_DEVICE"); fake != nullptr && *fake != '\0') {
    if (std::find(paths.begin(), paths.end(), fake) == paths.end()) paths.emplace_back(fake);
  }
  return paths;
}

CameraListing list_cameras() {
  CameraListing listing;
  for (const std::string& path : v4l2_node_paths()) {
    // Non-blocking: a busy or odd node must not hang the listing.
    const OwnedFd fd(::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC));
    if (!fd) {
      listing.unusable.push_back(path + ": " + std::strerror(errno));
      continue;
    }
    try {
      V4l2Listing node{path, query_identity(fd.get(), path), {}};
      if (!node.identity.capture || !node.identity.streaming) {
        listing.unusable.push_back(path + ": not a video capture node with streaming I/O (" +
                                   node.identity.card + ")");
        continue;
      }
      node.formats = enumerate_formats(fd.get());
      listing.v4l2.push_back(std::move(node));
    } catch (const Error& e) {
      listing.unusable.push_back(e.what());
    }
  }
  try {
    const auto manager = shared_camera_manager();
    for (const auto& camera : manager->cameras()) listing.libcamera.push_back(describe(*camera));
  } catch (const Error& e) {
    listing.libcamera_error = e.what();
  }
  return listing;
}

}  // namespace shadescan
