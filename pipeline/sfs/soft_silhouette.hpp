#pragma once
// The object's mask as 0..1, blurred by a Gaussian of 2 px: the light's estimate reads the
// outline's normals off its gradient (a few px of blur turn a pixel staircase into a direction),
// the albedo divides its smoothed shading by it. Computed once per frame for both.

#include <opencv2/core.hpp>

namespace shadescan {

constexpr double kSoftSilhouetteSigma = 2.0;  // px

// mask: CV_8U, 0 or 255. CV_32F of its size.
cv::Mat soft_silhouette(const cv::Mat& mask);

}  // namespace shadescan
