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

// CV_32F z = the height of the union of the mask's inscribed balls: max over inside pixels q of
// sqrt(d(q)^2 - |p - q|^2), d = inside_by. Each part of the mask is as thick as it is wide
// there, not as the widest part of its piece: a leg is a leg's cylinder beside the belly's dome
// (inflation() gives it the belly's curvature). A disc is a hemisphere, as with inflation().
cv::Mat ball_inflation(const cv::Mat& mask, const cv::Mat& inside_by);

// The prior color-sfs fuses its shading with: the mean of inflation() and ball_inflation().
// Neither is right on every body. A camel's neck and legs are as high as its hump would make them
// (inflation() is the better, kiosk draws 0-19: 0.181 against 0.206), a cow's legs lie lower than
// its belly (ball_inflation(): 0.208 against 0.228); the mean is within 0.011 of the better of
// the two on every scene of the benchmark, ahead of both on the scanned shapes' mean and within
// 0.003 of the balls on the analytic scenes' (eval/README-eval.md, "The union of balls").
cv::Mat silhouette_prior(const cv::Mat& mask, const cv::Mat& inside_by);

}  // namespace shadescan
