#pragma once
// A frame as the camera delivered it, copied out of the driver's buffer so that the buffer can
// go back to the driver at once; decoded to BGR only if the daemon takes it.

#include <chrono>
#include <cstdint>
#include <vector>

namespace shadescan {

struct RawFrame {
  std::vector<unsigned char> bytes;
  std::uint32_t fourcc = 0;  // V4L2 fourcc (YUYV, MJPG, GREY; libcamera formats are mapped)
  int width = 0;
  int height = 0;
  int bytes_per_line = 0;  // 0 for compressed formats
  std::chrono::system_clock::time_point captured_at;
};

}  // namespace shadescan
