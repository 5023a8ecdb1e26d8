#pragma once
// What every source hands the daemon: one decoded picture and where and when it came from.

#include <chrono>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "base/error.hpp"

namespace shadescan {

struct Frame {
  cv::Mat bgr;  // 8-bit, 3 channels
  // Instead of bgr, from a source told to hand_out_encoded(): the input's bytes, decoded by
  // decode_frame on whichever thread runs the pipeline.
  std::vector<unsigned char> encoded;
  std::int64_t max_pixels = 0;  // the bound decode_frame applies
  std::chrono::system_clock::time_point captured_at;
  std::uint64_t sequence = 0;  // counts frames of this source from 0
  std::string origin;          // input file name or device path, as records report it

  // Identity of the input independent of when it was read (the watch source hashes content and
  // name), so that publishing it again after a crash replaces the model instead of adding one.
  // Empty for live frames: every capture is new.
  std::string content_key;
  // Set when the input could not be turned into a picture (bgr is then empty): the daemon records
  // the reason instead of running the pipeline.
  std::optional<Error> failure;
};

// Decodes `encoded` into bgr (or sets failure), and lets go of the bytes; a frame already
// decoded or failed is left as it is.
void decode_frame(Frame& frame);

}  // namespace shadescan
