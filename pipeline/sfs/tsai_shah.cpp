#include "pipeline/sfs/tsai_shah.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

namespace shadescan {

cv::Mat tsai_shah(const cv::Mat& brightness, const cv::Mat& mask, int iterations) {
  cv::Mat z = cv::Mat::zeros(mask.size(), CV_32F);
  if (cv::countNonZero(mask) == 0) return z;
  // Only the object's box is iterated; a one-pixel margin supplies the backward neighbours.
  const cv::Rect frame(0, 0, mask.cols, mask.rows);
  const cv::Rect box = cv::boundingRect(mask);
  const cv::Rect work = (box + cv::Size(1, 1) - cv::Point(1, 1)) & frame;
  constexpr double kMinSlope = 1e-3;  // floor of f'
  constexpr double kMaxStep = 1.0;    // px per iteration
  cv::Mat next = z.clone();
  for (int it = 0; it < iterations; ++it) {
    for (int y = std::max(work.y, 1); y < work.y + work.height; ++y) {
      const auto* m = mask.ptr<unsigned char>(y);
      const auto* e = brightness.ptr<float>(y);
      const auto* zr = z.ptr<float>(y);
      const auto* zu = z.ptr<float>(y - 1);
      auto* out = next.ptr<float>(y);
      for (int x = std::max(work.x, 1); x < work.x + work.width; ++x) {
        if (m[x] == 0) continue;
        const double p = zr[x] - zr[x - 1], q = zr[x] - zu[x];
        const double pq = 1 + p * p + q * q;
        const double f = e[x] - 1 / std::sqrt(pq);
        double df = (p + q) / (pq * std::sqrt(pq));
        if (std::abs(df) < kMinSlope) df = kMinSlope;
        out[x] = static_cast<float>(zr[x] + std::clamp(-f / df, -kMaxStep, kMaxStep));
      }
    }
    // Pixels outside the mask are 0 in both buffers and every pixel inside is rewritten.
    std::swap(z, next);
  }
  return z;
}

}  // namespace shadescan
