#pragma once
// Broken frames are refused before anything decodes them (the ustreamer lesson): cheap cameras
// deliver truncated buffers and MJPEG frames cut off mid-transfer.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace shadescan {

// Why a frame is unusable, or nullopt when it is fine to decode.
std::optional<std::string> frame_defect(std::uint32_t fourcc, int width, int height,
                                        int bytes_per_line, std::span<const unsigned char> bytes);

}  // namespace shadescan
