#pragma once
// The silhouette prior: each part of the mask taken for a round body as thick as it is wide
// (Teddy's inflation, Igarashi et al. 1999, in its simplest closed form). It knows nothing of the
// shading, and is what a shape from shading must at least match on bodies that hide parts of
// themselves (animals, figurines), where shading misleads more than it tells.

#include <opencv2/core.hpp>

namespace shadescan {

// CV_32F z = sqrt(d (2 R - d)) inside mask, 0 outside: d the pixel's distance to the outline
// (inside_by, distance_inside(mask)), R the largest d of its 8-connected part. A disc comes out
// a hemisphere; z is in the unit of d.
cv::Mat inflation(const cv::Mat& mask, const cv::Mat& inside_by);

}  // namespace shadescan
