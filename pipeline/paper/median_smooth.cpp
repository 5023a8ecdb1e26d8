#include "pipeline/paper/median_smooth.hpp"

#include <algorithm>
#include <cmath>

namespace shadescan {

std::vector<double> median_smooth(const std::vector<cv::Point2f>& points,
                                  const std::vector<double>& depth, double radius) {
  if (radius <= 0 || points.empty()) return depth;

  // Buckets of side `radius`: the search circle of a vertex lies within its 3x3 buckets, so the
  // filter is linear in the vertex count instead of quadratic.
  cv::Point2f lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo.x = std::min(lo.x, p.x), lo.y = std::min(lo.y, p.y);
    hi.x = std::max(hi.x, p.x), hi.y = std::max(hi.y, p.y);
  }
  const int cols = static_cast<int>((hi.x - lo.x) / radius) + 1;
  const int rows = static_cast<int>((hi.y - lo.y) / radius) + 1;
  auto cell_of = [&](const cv::Point2f& p) {
    return cv::Point(static_cast<int>((p.x - lo.x) / radius),
                     static_cast<int>((p.y - lo.y) / radius));
  };
  // Counting sort of the vertices by bucket: two flat arrays, no per-bucket allocation.
  std::vector<int> start(static_cast<std::size_t>(cols) * rows + 1, 0);
  for (const auto& p : points) {
    const auto c = cell_of(p);
    ++start[c.y * cols + c.x + 1];
  }
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<int> members(points.size());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int v = 0; v < static_cast<int>(points.size()); ++v) {
      const auto c = cell_of(points[v]);
      members[fill[c.y * cols + c.x]++] = v;
    }
  }

  const double r2 = radius * radius;
  std::vector<double> out(depth.size());
  std::vector<double> window;
  for (std::size_t v = 0; v < points.size(); ++v) {
    window.clear();
    const auto c = cell_of(points[v]);
    for (int cy = std::max(0, c.y - 1); cy <= std::min(rows - 1, c.y + 1); ++cy) {
      for (int cx = std::max(0, c.x - 1); cx <= std::min(cols - 1, c.x + 1); ++cx) {
        const int cell = cy * cols + cx;
        for (int i = start[cell]; i < start[cell + 1]; ++i) {
          const int w = members[i];
          const double dx = points[w].x - points[v].x, dy = points[w].y - points[v].y;
          if (dx * dx + dy * dy <= r2) window.push_back(depth[w]);
        }
      }
    }
    const auto mid = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
    std::nth_element(window.begin(), mid, window.end());
    double median = *mid;
    if (window.size() % 2 == 0) median = (median + *std::max_element(window.begin(), mid)) / 2;
    out[v] = median;
  }
  return out;
}

}  // namespace shadescan
