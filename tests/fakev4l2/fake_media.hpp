#pragma once
// One open file of the fake camera's media controller node (/dev/media99): the topology a UVC
// camera's media device reports, for libcamera's enumeration and its uvcvideo pipeline handler.

#include <cstdint>

#include "fake_config.hpp"
#include "fake_device.hpp"

namespace shadescan::fakev4l2 {

class FakeMedia {
 public:
  explicit FakeMedia(const FakeConfig& config);

  // `arg` is the fake's copy of the argument (see ioctl_fake); arrays it points to are the
  // caller's memory. 0 or -errno.
  int ioctl(unsigned long request, void* arg);

 private:
  PlugState& plug_;
  std::uint64_t generation_;  // the plug-in this file belongs to: after an unplug, ENODEV
};

}  // namespace shadescan::fakev4l2
