#include "pipeline/paper/intensity.hpp"

#include <algorithm>
#include <cmath>

#include "base/error.hpp"
#include "base/order_statistics.hpp"
#include "pipeline/pixel_values.hpp"

namespace shadescan {

IntensityKind parse_intensity(std::string_view name) {
  if (name == "value") return IntensityKind::value;
  if (name == "gray") return IntensityKind::gray;
  throw Error(ErrorKind::usage, "intensity '" + std::string(name) + "' is not 'value' or 'gray'");
}

std::vector<cv::Point> sample_pixels(const cv::Mat& mask, const std::vector<cv::Point2f>& points) {
  constexpr int kSearch = 4;  // outline vertices sit on object pixels; others are within a pixel
  std::vector<cv::Point> out;
  out.reserve(points.size());
  const cv::Rect frame(0, 0, mask.cols, mask.rows);
  for (const auto& p : points) {
    cv::Point q(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    q.x = std::clamp(q.x, 0, mask.cols - 1);
    q.y = std::clamp(q.y, 0, mask.rows - 1);
    if (mask.at<unsigned char>(q) == 0) {
      int best = kSearch * kSearch * 2 + 1;
      cv::Point nearest = q;
      for (int dy = -kSearch; dy <= kSearch; ++dy) {
        for (int dx = -kSearch; dx <= kSearch; ++dx) {
          const cv::Point c(q.x + dx, q.y + dy);
          const int d = dx * dx + dy * dy;
          if (d < best && frame.contains(c) && mask.at<unsigned char>(c) != 0) {
            best = d;
            nearest = c;
          }
        }
      }
      q = nearest;
    }
    out.push_back(q);
  }
  return out;
}

std::vector<double> sample_levels(const cv::Mat& bgr, const std::vector<cv::Point>& pixels,
                                  IntensityKind kind, double depth_scale) {
  std::vector<double> out;
  out.reserve(pixels.size());
  for (const auto& q : pixels) {
    const auto& c = bgr.at<cv::Vec3b>(q);
    const double i = kind == IntensityKind::value ? hsv_value(c) : rgb_gray(c);
    out.push_back(std::round(i * depth_scale));
  }
  return out;
}

std::vector<double> sample_levels_median(const cv::Mat& bgr, const cv::Mat& mask,
                                         const std::vector<cv::Point>& pixels,
                                         const std::vector<char>& patch, IntensityKind kind,
                                         double depth_scale, int radius) {
  std::vector<double> out = sample_levels(bgr, pixels, kind, depth_scale);
  if (radius <= 0) return out;
  const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
  // V is max(B, G, R) / 255, monotone in the byte: the median of the bytes gives the same
  // level as the median of the values, and a selection among bytes costs a fraction of one
  // among doubles (this stage was 7 % of the whole `paper` frame at 1080p).
  std::vector<unsigned char> bytes;
  std::vector<double> values;
  const std::size_t side = static_cast<std::size_t>(2 * radius + 1);
  bytes.reserve(side * side);
  values.reserve(side * side);
  for (std::size_t v = 0; v < pixels.size(); ++v) {
    if (!patch[v]) continue;
    const cv::Point q = pixels[v];
    const cv::Rect square =
        cv::Rect(q.x - radius, q.y - radius, 2 * radius + 1, 2 * radius + 1) & frame;
    bytes.clear();
    values.clear();
    for (int y = square.y; y < square.y + square.height; ++y) {
      const auto* m = mask.ptr<unsigned char>(y);
      const auto* c = bgr.ptr<cv::Vec3b>(y);
      for (int x = square.x; x < square.x + square.width; ++x) {
        if (m[x] == 0) continue;
        if (kind == IntensityKind::value) {
          bytes.push_back(std::max({c[x][0], c[x][1], c[x][2]}));
        } else {
          values.push_back(rgb_gray(c[x]));
        }
      }
    }
    if (bytes.empty() && values.empty()) continue;  // q on no object pixel: keep its own reading
    if (kind == IntensityKind::value) {
      const unsigned char mid = median_in_place(bytes);
      out[v] = std::round(hsv_value(cv::Vec3b(mid, mid, mid)) * depth_scale);
    } else {
      out[v] = std::round(median_in_place(values) * depth_scale);
    }
  }
  return out;
}

std::vector<cv::Vec3b> sample_colors(const cv::Mat& bgr, const std::vector<cv::Point>& pixels) {
  std::vector<cv::Vec3b> out;
  out.reserve(pixels.size());
  for (const auto& q : pixels) out.push_back(bgr.at<cv::Vec3b>(q));
  return out;
}

}  // namespace shadescan
