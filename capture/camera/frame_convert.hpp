#pragma once
// Camera pixel formats to the pipeline's 8-bit BGR.

#include <opencv2/core.hpp>

#include "capture/camera/raw_frame.hpp"

namespace shadescan {

// Throws Error(bad_input) when the frame cannot be decoded (call frame_defect first).
cv::Mat to_bgr(const RawFrame& frame);

}  // namespace shadescan
