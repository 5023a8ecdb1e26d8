#include "pipeline/sfs/cast_shadow.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "base/order_statistics.hpp"

namespace shadescan {
namespace {

// Lit by the ambient light alone a shadow reads a (0.25 on the kiosk renders) of the lit
// backdrop; the backdrop at an object's foot, which hides some of the ambient, reads 0.85 and
// more. Halfway the penumbra is crossed at its middle.
constexpr double kShadowRatio = 0.6;
constexpr int kLeastShadowPixels = 30;

}  // namespace

CastShadow read_cast_shadow(const cv::Mat& bgr, const cv::Mat& mask, const cv::Mat& light_field) {
  CastShadow out;
  if (light_field.type() != CV_32F || mask.type() != CV_8U || bgr.type() != CV_8UC3 ||
      light_field.size() != mask.size() || bgr.size() != mask.size() || mask.empty())
    return out;
  const double area = cv::countNonZero(mask);
  if (area == 0) return out;
  // How far from the object a shadow reaches is its height times tan(tilt): up to about half its
  // width for an object as tall as it is wide under a lamp 25 deg off the axis.
  const float reach = static_cast<float>(std::max(6.0, 0.5 * std::sqrt(area)));
  // The backdrop darker than the shadow threshold first: a pass of comparisons, and most frames
  // have few such pixels.
  cv::Mat in_shadow = cv::Mat::zeros(mask.size(), CV_8U);
  cv::Mat ratio_at(mask.size(), CV_32F, cv::Scalar(1));
  int dark = 0;
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* c = bgr.ptr<cv::Vec3b>(y);
    const auto* f = light_field.ptr<float>(y);
    auto* s = in_shadow.ptr<unsigned char>(y);
    auto* r = ratio_at.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x) {
      const int sum = c[x][0] + c[x][1] + c[x][2];
      if (m[x] != 0 || f[x] <= 1 || sum >= 3 * kShadowRatio * f[x]) continue;
      s[x] = 255;
      r[x] = static_cast<float>(sum / (3.0 * f[x]));
      ++dark;
    }
  }
  if (dark < kLeastShadowPixels) return out;
  // The distance to the object; its gradient points away from the nearest object pixel.
  cv::Mat outside;
  cv::distanceTransform(mask == 0, outside, cv::DIST_L2, 3);
  double sx = 0, sy = 0;
  std::vector<double> ratios;
  in_shadow.row(0).setTo(0);
  in_shadow.row(mask.rows - 1).setTo(0);
  in_shadow.col(0).setTo(0);
  in_shadow.col(mask.cols - 1).setTo(0);
  for (int y = 1; y + 1 < mask.rows; ++y) {
    auto* s = in_shadow.ptr<unsigned char>(y);
    const auto* r = ratio_at.ptr<float>(y);
    const auto* d = outside.ptr<float>(y);
    const auto* up = outside.ptr<float>(y - 1);
    const auto* down = outside.ptr<float>(y + 1);
    for (int x = 1; x + 1 < mask.cols; ++x) {
      if (s[x] == 0) continue;
      const double gx = d[x + 1] - d[x - 1], gy = down[x] - up[x], len = std::hypot(gx, gy);
      if (d[x] > reach || len < 1e-6) {
        s[x] = 0;  // dark, but not the object's shadow: no part of the core either
        continue;
      }
      sx += gx / len;
      sy += gy / len;
      ratios.push_back(r[x]);
    }
  }
  if (ratios.size() < static_cast<std::size_t>(kLeastShadowPixels)) return out;
  const double n = static_cast<double>(ratios.size());
  out.pixels = static_cast<int>(ratios.size());
  out.azimuth = std::atan2(-sy, -sx);
  out.concentration = std::hypot(sx, sy) / n;
  // The darkness is read in the shadow's core, a pixel in from its edge: a narrow shadow (a lamp
  // near the axis) is mostly penumbra, which reads it too light (the sphere-on-plate, lamps 12-17
  // deg: an ambient share of 0.27-0.40 read from all of it, 0.22-0.26 from the core; a quarter
  // is rendered).
  cv::Mat core;
  cv::erode(in_shadow, core, cv::Mat());
  std::vector<double> deep;
  for (int y = 0; y < core.rows; ++y) {
    const auto* k = core.ptr<unsigned char>(y);
    const auto* r = ratio_at.ptr<float>(y);
    for (int x = 0; x < core.cols; ++x)
      if (k[x] != 0) deep.push_back(r[x]);
  }
  out.ratio = deep.size() >= static_cast<std::size_t>(kLeastShadowPixels) ? median_in_place(deep)
                                                                          : median_in_place(ratios);
  return out;
}

}  // namespace shadescan
