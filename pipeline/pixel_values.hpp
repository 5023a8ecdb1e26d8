#pragma once
// The two intensities of the paper (Section IV-D, Fig. 11), in 0..1, defined once for every
// stage that reads them: HSV V = max(R, G, B), and RGB grey = 0.299 R + 0.587 G + 0.114 B.

#include <algorithm>
#include <opencv2/core.hpp>

namespace shadescan {

// c is B, G, R as OpenCV stores it (8-bit pixels or float colour centres).
template <typename T>
double hsv_value(const cv::Vec<T, 3>& c) {
  return static_cast<double>(std::max({c[0], c[1], c[2]})) / 255.0;
}

template <typename T>
double rgb_gray(const cv::Vec<T, 3>& c) {
  return (0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2]) / 255.0;
}

// HSV V of every pixel of a CV_8UC3 image, as CV_32F in 0..1 (linear in the shading for a
// Lambertian paint).
cv::Mat value_image(const cv::Mat& bgr);

}  // namespace shadescan
