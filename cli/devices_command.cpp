// `shadescan devices`: the cameras a kiosk could use, as the daemon would see them.
#include <iostream>

#include "capture/camera/camera_listing.hpp"
#include "commands.hpp"

namespace shadescan::cli {
namespace {

void print_format(const V4l2Format& format) {
  std::cout << "    " << fourcc_to_string(format.fourcc) << " (" << format.description << ")";
  if (format.min_size && format.max_size) {
    std::cout << " " << format.min_size->width << 'x' << format.min_size->height << " to "
              << format.max_size->width << 'x' << format.max_size->height;
  }
  for (const FrameSize& size : format.sizes) std::cout << ' ' << size.width << 'x' << size.height;
  std::cout << '\n';
}

void print_listing(const CameraListing& listing) {
  std::cout << "V4L2 capture devices:\n";
  if (listing.v4l2.empty()) std::cout << "  none found\n";
  for (const V4l2Listing& node : listing.v4l2) {
    std::cout << "  " << node.path << ": " << node.identity.card << " (driver "
              << node.identity.driver << ", " << node.identity.bus_info << ")\n";
    if (node.formats.empty()) std::cout << "    no formats listed\n";
    for (const V4l2Format& format : node.formats) print_format(format);
  }
  for (const std::string& note : listing.unusable) std::cout << "  skipped " << note << '\n';
  std::cout << "libcamera cameras:\n";
  if (!listing.libcamera_error.empty()) {
    std::cout << "  unavailable: " << listing.libcamera_error << '\n';
  } else if (listing.libcamera.empty()) {
    std::cout << "  none found\n";
  }
  for (const LibcameraListing& camera : listing.libcamera) {
    std::cout << "  " << camera.id;
    if (!camera.model.empty()) std::cout << ": " << camera.model;
    std::cout << '\n';
    if (camera.formats.empty()) std::cout << "    no formats listed\n";
    for (const LibcameraFormat& format : camera.formats) {
      std::cout << "    " << format.pixel_format;
      for (const FrameSize& size : format.sizes)
        std::cout << ' ' << size.width << 'x' << size.height;
      std::cout << '\n';
    }
  }
  if (listing.v4l2.empty() && listing.libcamera.empty()) {
    std::cout << "No camera found: plug in a UVC camera, or check /dev/video* permissions "
                 "(group video).\n";
  }
}

}  // namespace

void add_devices_command(CLI::App& app) {
  CLI::App* devices = app.add_subcommand("devices",
                                         "List V4L2 capture devices (formats, sizes) and libcamera "
                                         "cameras");
  devices->callback([] { print_listing(list_cameras()); });
}

}  // namespace shadescan::cli
