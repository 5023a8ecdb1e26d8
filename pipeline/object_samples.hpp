#pragma once
// Object pixels for the colour clusterings (k-means of the cutting stage, paints of color-sfs):
// clustering every pixel of a frame costs 25-150 ms, a sample of a few thousand about 2 ms.

#include <opencv2/core.hpp>
#include <vector>

namespace shadescan {

// The object pixels (mask non-zero) of a regular grid over the mask's bounding box, spaced so
// that about `samples` of them fall on the object. Row by row, left to right.
std::vector<cv::Point> object_sample_grid(const cv::Mat& mask, int samples);

}  // namespace shadescan
