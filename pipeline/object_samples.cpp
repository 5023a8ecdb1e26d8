#include "pipeline/object_samples.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace shadescan {

std::vector<cv::Point> object_sample_grid(const cv::Mat& mask, int samples) {
  const cv::Rect box = cv::boundingRect(mask);
  const int area = std::max(1, cv::countNonZero(mask(box)));
  const int stride = std::max(
      1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(area) / std::max(1, samples)))));
  std::vector<cv::Point> out;
  out.reserve(static_cast<std::size_t>(area / (stride * stride) + 16));
  for (int y = box.y; y < box.y + box.height; y += stride) {
    const auto* m = mask.ptr<unsigned char>(y);
    for (int x = box.x; x < box.x + box.width; x += stride) {
      if (m[x] != 0) out.emplace_back(x, y);
    }
  }
  return out;
}

}  // namespace shadescan
