#pragma once
// Stage 4, depth extraction (Section IV-D): the intensity at each vertex is its depth.

#include <opencv2/core.hpp>
#include <string_view>
#include <vector>

namespace shadescan {

enum class IntensityKind {
  value,  // HSV V = max(R, G, B): yellow and red of equal shading get equal depth (Fig. 11)
  gray,   // RGB grey (0.299 R + 0.587 G + 0.114 B), Eq. (1) on the grey image
};

IntensityKind parse_intensity(std::string_view name);  // throws Error(usage)

// The pixel each vertex reads: its own, or where it lies on a background pixel (a contour vertex
// on the edge, a constraint intersection), the nearest object pixel.
std::vector<cv::Point> sample_pixels(const cv::Mat& mask, const std::vector<cv::Point2f>& points);

// Intensity in 0..1 times depth_scale, rounded to an integer level so that the flat-region search
// can test levels for equality as the paper does.
std::vector<double> sample_levels(const cv::Mat& bgr, const std::vector<cv::Point>& pixels,
                                  IntensityKind kind, double depth_scale);

// As sample_levels, but where `patch[v]` is set, vertex v's intensity is the median of the
// object pixels (mask != 0) within `radius` px of its pixel, a (2 radius + 1)^2 square.
std::vector<double> sample_levels_median(const cv::Mat& bgr, const cv::Mat& mask,
                                         const std::vector<cv::Point>& pixels,
                                         const std::vector<char>& patch, IntensityKind kind,
                                         double depth_scale, int radius);

std::vector<cv::Vec3b> sample_colors(const cv::Mat& bgr, const std::vector<cv::Point>& pixels);

}  // namespace shadescan
