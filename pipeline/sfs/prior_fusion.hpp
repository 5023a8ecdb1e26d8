#pragma once
// Shading fused with the silhouette prior (inflation.hpp). The eikonal solve reads every slope
// from the shading; on a body that hides parts of itself (legs in front of a belly, folds) the
// shading misleads it, and under a kiosk's lamp the light it assumes is only approximately
// there. The silhouette knows less but is never misled. Where the two agree the shading is taken
// for what it adds; where they disagree, or the light had to be corrected for, the depth leans on
// the silhouette.

#include <opencv2/core.hpp>

namespace shadescan {

// The share of the shading's depth in the fused one, from the correlation of the shading's depth
// with the inflated silhouette over the mask (`agreement`, -1..1), whether the light the rim
// showed departs from the paper's lamp at the camera (`measured_light`), and whether the paints
// were told apart within their tolerance (`paints_settled`, Materials::settled). 0..1.
double shading_share(double agreement, bool measured_light, bool paints_settled = false);

// depth: CV_32F, the shading's depth inside mask (CV_8U); inflated: inflation(mask, inside_by) in
// depth's grid (the caller may have it already); `scale`: depth units per grid px. Replaces depth
// inside the mask by share * depth + (1 - share) * k * inflation, k per 8-connected part the
// least-squares scale of the inflation to the depth (so that the prior brings its shape, not its
// height). Returns the share used.
double fuse_with_inflation(cv::Mat& depth, const cv::Mat& mask, const cv::Mat& inflated,
                           double scale, bool measured_light, bool paints_settled = false);

}  // namespace shadescan
