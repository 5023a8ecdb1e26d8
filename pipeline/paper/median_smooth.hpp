#pragma once
// Stage 7, smoothing (end of Section IV): a median over a search circle around each vertex.

#include <opencv2/core.hpp>
#include <vector>

namespace shadescan {

// Each vertex takes the median depth of every vertex within `radius` of it in the image plane
// (itself included), all read from the depths before the filter. An even count takes the mean of
// the two middle values.
std::vector<double> median_smooth(const std::vector<cv::Point2f>& points,
                                  const std::vector<double>& depth, double radius);

}  // namespace shadescan
