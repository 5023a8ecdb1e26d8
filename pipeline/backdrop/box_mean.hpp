#pragma once
// The 3x3 mean of an 8-bit colour frame, which the colour test and the rim bands read: what
// cv::blur(bgr, out, {3, 3}) gives, bit for bit (its rounding, its reflected border), in passes
// the compiler vectorises. OpenCV 4.6's own spends 0.7 ns on each channel value (4.4 ms of a
// 1080p frame).

#include <opencv2/core.hpp>

namespace shadescan {

// bgr: CV_8UC3. Frames under 2 x 2 go through cv::blur itself.
cv::Mat box_mean_3x3(const cv::Mat& bgr);

}  // namespace shadescan
