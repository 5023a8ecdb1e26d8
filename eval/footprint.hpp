#pragma once
// How well a model's outline covers the object: the area its triangles cover in the frame
// against the true mask. NRMSE scores depth only where there are vertices; a cast shadow taken
// for object, or a second object left out, shows here.

#include <opencv2/core.hpp>

#include "pipeline/reconstruct.hpp"

namespace shadescan::eval {

// The pixels the mesh's triangles cover (CV_8U, 255 = covered), in a frame of r.image_size.
cv::Mat footprint(const Reconstruction& r);

// |A and B| / |A or B| of the footprint and the true mask (255 = object); 1 when both are
// empty.
double footprint_iou(const Reconstruction& r, const cv::Mat& truth_mask);

// Where the footprint errs, to look at (CV_8UC3): white backdrop, grey where both cover, red
// where only the model does (a shadow or halo taken for object), blue where only the truth does
// (a part missed).
cv::Mat footprint_picture(const Reconstruction& r, const cv::Mat& truth_mask);

}  // namespace shadescan::eval
