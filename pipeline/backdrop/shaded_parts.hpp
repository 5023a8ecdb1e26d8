#pragma once
// An object's shaded side in a paint near the paper's colour. A cream or white paint turned away
// from the lamp gets the ambient light alone, as the paper in the object's cast shadow does
// beside it: the two are equally dark, and a pixel's chromaticity that dark is too noisy for the
// colour test to tell a cream from the paper (the ears of an animal lit from below vanish into
// the shadow behind them). Averaged over the part the paper's outline cuts out of the dim region,
// the paint's tint shows (0.015-0.028 from the paper's chromaticity on the kiosk renders) where
// the paper's in shadow stays within 0.01.

#include <opencv2/core.hpp>

#include "pipeline/backdrop/backdrop_model.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

// mask (CV_8U, 255 object) with its shaded parts: the pieces of the dim region beside it (the
// colour test's test_dim pixels, `pixels` its classes, colour_test.hpp) that the paper's Canny
// edges (params' thresholds) and a local tint test (the mean over ~15 x 15 px of the dim pixels
// at least 0.008 from the paper's chromaticity) cut apart, within 5 px of the mask and of at
// least 20 px, whose mean chromaticity, read more than 5 px from the mask, is away from the
// backdrop's by at least 0.013 and two standard errors (read that far out, the tint JPEG carries
// from a strong colour onto the paper has faded). bgr is the frame (CV_8UC3), backdrop its model;
// only the mask's bounding box and 48 px round it are read.
cv::Mat with_shaded_parts(const cv::Mat& mask, const cv::Mat& pixels, const cv::Mat& bgr,
                          const BackdropModel& backdrop, const Params& params);

}  // namespace shadescan
