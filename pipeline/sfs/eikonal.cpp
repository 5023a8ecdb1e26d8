#include "pipeline/sfs/eikonal.hpp"

#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "base/error.hpp"

namespace shadescan {

cv::Mat fast_marching(const cv::Mat& speed, const cv::Mat& mask, const cv::Mat& seeds,
                      double spacing) {
  if (speed.type() != CV_32F || mask.type() != CV_8U || seeds.type() != CV_8U ||
      speed.size() != mask.size() || seeds.size() != mask.size()) {
    throw Error(ErrorKind::usage,
                "fast_marching: speed must be CV_32F, mask and seeds CV_8U, all one size");
  }
  const int w = mask.cols, h = mask.rows;
  constexpr float kFar = std::numeric_limits<float>::infinity();
  // A one-pixel frame of walls around the image spares every neighbour lookup a bounds check.
  const int W = w + 2, H = h + 2;
  std::vector<float> z(static_cast<std::size_t>(W) * H, kFar);
  std::vector<char> settled(z.size(), 0);
  std::vector<char> open(z.size(), 0);      // solved for: inside the mask and not a seed
  std::vector<float> cost(z.size(), 0.0f);  // F times the grid spacing
  for (int y = 0; y < h; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* s = seeds.ptr<unsigned char>(y);
    const auto* f = speed.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y + 1) * W + (x + 1);
      cost[i] = static_cast<float>(f[x] * spacing);
      if (s[x] != 0) {
        z[i] = 0;
        settled[i] = 1;
      } else if (m[x] != 0) {
        open[i] = 1;
      }
    }
  }

  // The upwind quadratic (z - a)^2 + (z - b)^2 = f^2 over the smaller settled neighbour of each
  // axis; where the two differ by more than f, only the smaller one is upwind. f is the mean of
  // the slope here and at the upwind neighbours (the trapezoid rule): the slope changes fastest
  // near a rim, where the value at one end alone underestimates the rise. A seed has no slope of
  // its own and lends the pixel's.
  auto solve = [&](std::size_t i) {
    auto upwind = [&](std::size_t p, std::size_t q) {
      const double zp = settled[p] ? z[p] : kFar, zq = settled[q] ? z[q] : kFar;
      return zp <= zq ? std::make_pair(zp, p) : std::make_pair(zq, q);
    };
    const auto [a, ia] = upwind(i - 1, i + 1);
    const auto [b, ib] = upwind(i - W, i + W);
    auto slope_at = [&](std::size_t j) { return open[j] ? cost[j] : cost[i]; };
    if (std::isinf(b) || (!std::isinf(a) && b - a >= 0.5 * (cost[i] + slope_at(ia)))) {
      return a + 0.5 * (cost[i] + slope_at(ia));
    }
    if (std::isinf(a) || a - b >= 0.5 * (cost[i] + slope_at(ib))) {
      return b + 0.5 * (cost[i] + slope_at(ib));
    }
    const double f = 0.5 * cost[i] + 0.25 * (slope_at(ia) + slope_at(ib));
    if (std::abs(a - b) >= f) return std::min(a, b) + f;
    return 0.5 * (a + b + std::sqrt(2 * f * f - (a - b) * (a - b)));
  };

  using Entry = std::pair<float, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> trial;
  auto offer = [&](std::size_t i) {
    if (settled[i] || !open[i]) return;
    const float v = static_cast<float>(solve(i));
    if (v < z[i]) {
      z[i] = v;
      trial.push({v, i});
    }
  };
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (!open[i]) continue;
    if (settled[i - 1] || settled[i + 1] || settled[i - W] || settled[i + W]) offer(i);
  }
  while (!trial.empty()) {
    const auto [v, i] = trial.top();
    trial.pop();
    if (settled[i] || v > z[i]) continue;  // a stale entry, superseded by a smaller value
    settled[i] = 1;
    offer(i - 1);
    offer(i + 1);
    offer(i - W);
    offer(i + W);
  }

  cv::Mat out(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y + 1) * W + x + 1;
      out.at<float>(y, x) = open[i] && settled[i] ? z[i] : 0.0f;
    }
  }
  return out;
}

}  // namespace shadescan
