#pragma once
// The pictures the fake camera "sees": the images of FAKEV4L2_FRAMES (or a generated pattern),
// scaled to the negotiated size and encoded once in the negotiated pixel format.

#include <cstdint>
#include <string>
#include <vector>

namespace shadescan::fakev4l2 {

using Payload = std::vector<unsigned char>;

// One payload per image, in name order. MJPEG payloads have their DHT segments removed unless
// keep_dht, as UVC cameras send them (the receiver must insert the standard tables).
std::vector<Payload> encode_frames(const std::string& frames_dir, std::uint32_t fourcc, int width,
                                   int height, bool keep_dht);

// Bytes the driver reserves per buffer for a format, as sizeimage.
std::uint32_t size_image(std::uint32_t fourcc, int width, int height);
std::uint32_t bytes_per_line(std::uint32_t fourcc, int width);

}  // namespace shadescan::fakev4l2
