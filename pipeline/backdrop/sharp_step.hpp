#pragma once
// What tells an object's silhouette from a shadow's edge where colour cannot (a paint of the
// paper's chromaticity, dark or grey): a silhouette ends on the lit paper in one sharp step, a
// shadow in a penumbra a few px wide.

#include <algorithm>
#include <opencv2/core.hpp>

#include "pipeline/backdrop/backdrop_model.hpp"

namespace shadescan {

// A silhouette's step onto the paper, as a share of the lit backdrop. A penumbra of a few px
// climbs at most ~0.2 of it over the same 2-3 px (a Gaussian edge of sigma 3 px from a quarter
// of the lit paper: 0.2), an antialiased silhouette from a dark rim 0.5 or more.
inline constexpr float sharp_step = 0.3f;
// The paper beyond the step: lit, not the inside of a shadow.
inline constexpr float lit_paper = 0.85f;

inline float sum_at(const cv::Mat& bgr, int row, int col) {
  const cv::Vec3b& p = bgr.at<cv::Vec3b>(row, col);
  return float(p[0]) + p[1] + p[2];
}

// The darkest pixel (its B + G + R) of the 3x3 around p: a region's outermost pixels are often
// paper dimmed only in the 3x3 mean the colour test reads, the silhouette's step a pixel further
// in.
inline float darkest_around(const cv::Mat& bgr, cv::Point p) {
  float darkest = 3 * 255;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      darkest = std::min(darkest, sum_at(bgr, std::clamp(p.y + dy, 0, bgr.rows - 1),
                                         std::clamp(p.x + dx, 0, bgr.cols - 1)));
  return darkest;
}

// True when the side from p (inside, `darkest` its darkest_around) to its 4-neighbour q
// (outside) is a silhouette's sharp step: the paper, q or the pixel beyond it (an antialiased
// silhouette's half pixel), lit and brighter than `darkest` by sharp_step of the lit backdrop.
inline bool is_sharp_step(const cv::Mat& bgr, const BackdropModel& backdrop, cv::Point p,
                          cv::Point q, float darkest, float paper = lit_paper) {
  const int x2 = std::clamp(2 * q.x - p.x, 0, bgr.cols - 1);
  const int y2 = std::clamp(2 * q.y - p.y, 0, bgr.rows - 1);
  const float beyond = std::max(sum_at(bgr, q.y, q.x), sum_at(bgr, y2, x2));
  const float lit = 3 * backdrop.brightness.at<float>(q);
  return beyond >= paper * lit && beyond - darkest >= sharp_step * lit;
}

}  // namespace shadescan
