#pragma once
// The fake device's script, read from the environment at each open of the device so that one
// process can run several scenarios. Every variable is documented in fakev4l2.cpp.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace shadescan::fakev4l2 {

struct FakeConfig {
  std::string device;                           // FAKEV4L2_DEVICE; empty = the fake is inactive
  std::string frames_dir;                       // FAKEV4L2_FRAMES; empty = a generated test pattern
  std::vector<std::uint32_t> formats;           // FAKEV4L2_FORMATS, fourccs in ENUM_FMT order
  std::optional<std::uint64_t> unplug_after;    // FAKEV4L2_UNPLUG_AFTER frames
  std::optional<std::int64_t> replug_after_ms;  // FAKEV4L2_REPLUG_AFTER_MS
  std::optional<std::uint64_t> stall_after;     // FAKEV4L2_STALL_AFTER frames (per open)
  std::optional<std::uint64_t> error_after;     // FAKEV4L2_ERROR_AFTER frames (per open)
  std::optional<std::uint64_t> first_frame_ms;  // FAKEV4L2_FIRST_FRAME_MS (per stream)
  bool short_frames = false;                    // FAKEV4L2_SHORT_FRAMES
  bool corrupt_mjpeg = false;                   // FAKEV4L2_CORRUPT_MJPEG
  bool keep_dht = false;                        // FAKEV4L2_MJPEG_KEEP_DHT
  std::vector<unsigned long> fail_once;         // FAKEV4L2_FAIL_ONCE, as ioctl request codes
};

// Only FAKEV4L2_DEVICE is needed to activate the fake; bad numbers are ignored (stderr note).
FakeConfig read_fake_config();

}  // namespace shadescan::fakev4l2
