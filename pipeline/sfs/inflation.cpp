#include "pipeline/sfs/inflation.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace shadescan {

cv::Mat inflation(const cv::Mat& mask, const cv::Mat& inside_by) {
  cv::Mat parts;
  const int count = cv::connectedComponents(mask, parts, 8, CV_32S);
  std::vector<float> radius(static_cast<std::size_t>(count), 0);
  for (int y = 0; y < mask.rows; ++y) {
    const auto* p = parts.ptr<int>(y);
    const auto* d = inside_by.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x) radius[p[x]] = std::max(radius[p[x]], d[x]);
  }
  cv::Mat z(mask.size(), CV_32F, cv::Scalar(0));
  for (int y = 0; y < mask.rows; ++y) {
    const auto* p = parts.ptr<int>(y);
    const auto* d = inside_by.ptr<float>(y);
    auto* out = z.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (p[x] > 0) out[x] = std::sqrt(std::max(0.0f, d[x] * (2 * radius[p[x]] - d[x])));
  }
  return z;
}

}  // namespace shadescan
