#pragma once
// Broken frames are refused before anything decodes them (the ustreamer lesson): cheap cameras
// deliver truncated buffers and MJPEG frames cut off mid-transfer.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace shadescan {

// The step between rows of an uncompressed frame: bytes_per_line, or the row's own bytes when the
// driver gave 0. frame_defect has checked that it holds a row.
std::size_t frame_stride(std::uint32_t fourcc, int width, int bytes_per_line);

// Why a frame is unusable, or nullopt when it is fine to decode: a size, a step (never below a
// row: negative or short steps are how a frame would make OpenCV read past its buffer), NV12's
// even size, and enough bytes for every row; for MJPEG the SOI and EOI markers.
std::optional<std::string> frame_defect(std::uint32_t fourcc, int width, int height,
                                        int bytes_per_line, std::span<const unsigned char> bytes);

}  // namespace shadescan
