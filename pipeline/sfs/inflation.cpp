#include "pipeline/sfs/inflation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace shadescan {
namespace {

constexpr float kNone = std::numeric_limits<float>::infinity();

// Where the parabola of one centre gives way to the next one's: at num / den along the line
// (den > 0). Kept as the fraction, so that placing a centre costs multiplications, not a division.
struct Crossing {
  double num, den;
};

// Felzenszwalb & Huttenlocher's lower envelope of parabolas: out[p] = min_q (p - q)^2 + f[q]
// over the q with a finite f, in O(n). `at` and `from` are scratch of n: the envelope's centres
// and where each starts to be the lowest.
void envelope(const float* f, int n, float* out, std::vector<int>& at,
              std::vector<Crossing>& from) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kNone) continue;
    const double fq = f[q] + static_cast<double>(q) * q;
    // The new parabola is below the last one kept beyond their crossing s; the last one is no
    // part of the envelope when s falls before where it began.
    while (k >= 0) {
      const int r = at[k];
      const Crossing s{fq - (f[r] + static_cast<double>(r) * r), 2.0 * (q - r)};
      if (k == 0 || s.num * from[k].den > from[k].num * s.den) {
        ++k;
        at[k] = q;
        from[k] = s;
        break;
      }
      --k;
    }
    if (k < 0) {
      k = 0;
      at[0] = q;
    }
  }
  if (k < 0) {
    std::fill(out, out + n, kNone);
    return;
  }
  int j = 0;
  for (int p = 0; p < n; ++p) {
    while (j < k && from[j + 1].num < p * from[j + 1].den) ++j;
    const float d = static_cast<float>(p - at[j]);
    out[p] = d * d + f[at[j]];
  }
}

}  // namespace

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

cv::Mat ball_inflation(const cv::Mat& mask, const cv::Mat& inside_by) {
  cv::Mat z(mask.size(), CV_32F, cv::Scalar(0));
  // No ball reaches past the mask's bounding box, and no pixel outside it is asked for.
  const cv::Rect box = cv::boundingRect(mask);
  if (box.empty()) return z;
  const int rows = box.height, cols = box.width;
  const int n = std::max(rows, cols);
  std::vector<int> at(static_cast<std::size_t>(n));
  std::vector<Crossing> from(static_cast<std::size_t>(n));
  // Along the rows first: -d^2 at every centre, so that the envelope's minimum is -(the highest
  // ball's height)^2. Written transposed, so that the columns' pass runs along rows too.
  cv::Mat across(cols, rows, CV_32F);
  std::vector<float> line(static_cast<std::size_t>(n)), lowest(line);
  for (int y = 0; y < rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(box.y + y) + box.x;
    const auto* d = inside_by.ptr<float>(box.y + y) + box.x;
    for (int x = 0; x < cols; ++x) line[x] = m[x] ? -d[x] * d[x] : kNone;
    envelope(line.data(), cols, lowest.data(), at, from);
    for (int x = 0; x < cols; ++x) across.at<float>(x, y) = lowest[x];
  }
  cv::Mat down(cols, rows, CV_32F);
  for (int x = 0; x < cols; ++x) envelope(across.ptr<float>(x), rows, down.ptr<float>(x), at, from);
  for (int y = 0; y < rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(box.y + y) + box.x;
    auto* out = z.ptr<float>(box.y + y) + box.x;
    for (int x = 0; x < cols; ++x) {
      const float e = down.at<float>(x, y);
      if (m[x] && e < 0) out[x] = std::sqrt(-e);
    }
  }
  return z;
}

cv::Mat silhouette_prior(const cv::Mat& mask, const cv::Mat& inside_by) {
  // The balls' envelope on a grid half as fine, its height brought back by linear
  // interpolation: the union of balls is a smooth surface but for its creases, and its two passes
  // are branchy (0.3 against 1.5 ms on the 320x240 grid of a 640x480 frame; kiosk draws 0-19 of
  // the benchmark within 0.0002 of each other's mean).
  const cv::Size half((mask.cols + 1) / 2, (mask.rows + 1) / 2);
  cv::Mat coarse_mask, coarse_inside, coarse_balls, balls;
  cv::resize(mask, coarse_mask, half, 0, 0, cv::INTER_AREA);
  cv::threshold(coarse_mask, coarse_mask, 127, 255, cv::THRESH_BINARY);
  cv::resize(inside_by, coarse_inside, half, 0, 0, cv::INTER_AREA);
  coarse_balls = ball_inflation(coarse_mask, coarse_inside * 0.5);
  cv::resize(coarse_balls * 2, balls, mask.size(), 0, 0, cv::INTER_LINEAR);
  cv::Mat prior;
  cv::addWeighted(inflation(mask, inside_by), 0.5, balls, 0.5, 0, prior);
  prior.setTo(0, mask == 0);
  return prior;
}

}  // namespace shadescan
