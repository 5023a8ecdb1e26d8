#pragma once
// The dark rim the colour test leaves out. Under a lamp near the lens an object darkens towards
// its silhouette, and a paint close to the paper's colour (cream, white, grey on grey paper) is
// there dark with the paper's chromaticity within the lit backdrop's tolerance: a shadow to the
// colour test, whose mask then stops a few px inside the silhouette. A cast shadow beside an
// object looks the same pixel by pixel; what tells them apart is how each ends on the lit paper:
// a silhouette in one sharp step, a shadow in a penumbra a few px wide.

#include <opencv2/core.hpp>

#include "pipeline/backdrop/backdrop_model.hpp"

namespace shadescan {

// mask (CV_8U, 255 object) with its rim bands: the pixels within 6 px of it (4-connected steps
// through such pixels) that the colour test with the floor taken of the pixel's own sum
// (ChromaFloor::pixel) calls object, each taken where, within 12 px of it, at least 70 % of the
// band's outer edge is a silhouette's step (the paper there at least 85 % of the lit backdrop,
// and brighter than the band's darkest pixel next to it by 30 % of the lit backdrop, within 2-3
// px): a band running on from lit paper into the object's own cast shadow is taken along the
// paper and left along the shadow. bgr is the frame (CV_8UC3), smooth its 3x3 mean (what the
// colour test reads), backdrop its model; only the pixels near the mask are read.
cv::Mat with_rim_bands(const cv::Mat& mask, const cv::Mat& bgr, const cv::Mat& smooth,
                       const BackdropModel& backdrop);

}  // namespace shadescan
