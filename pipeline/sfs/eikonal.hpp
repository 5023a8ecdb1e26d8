#pragma once
// The eikonal equation |grad z| = F solved by fast marching (Sethian 1996; for shape from shading,
// Kimmel & Sethian 2001): z = 0 outside the mask, growing inwards from the silhouette.

#include <opencv2/core.hpp>

namespace shadescan {

// speed: CV_32F, F >= 0 per pixel (slope per unit of distance); mask: CV_8U, non-zero = solved.
// seeds: CV_8U, non-zero = z fixed at 0 (inside or outside the mask); every other pixel outside
// the mask, and the outside of the image, is a wall that fronts do not cross, so that a part of
// the silhouette whose depth is unknown (a cliff) constrains nothing.
// spacing: the distance between neighbouring grid points, in the unit z is wanted in.
// Returns CV_32F z: 0 outside the mask, on seeds and where no seed reaches. First-order upwind
// scheme on the 4-neighbourhood; each pixel is settled once, O(n log n).
cv::Mat fast_marching(const cv::Mat& speed, const cv::Mat& mask, const cv::Mat& seeds,
                      double spacing = 1.0);

// The same under a lamp off the camera's axis (Kimmel & Sethian 2001, the oblique light): with
// light = L (unit, towards the lamp, x right, y down, z towards the camera) and S = n . L, the
// march is in u = L . (x, y, z), which grows from the silhouette to the points that face the lamp
// (S = 1) as z does under the camera's lamp. speed is F = sqrt(1/S^2 - 1) as above; max_slope caps
// the rise of u per grid step where the surface turns edge-on to the camera (a slope, unitless).
// Seeds are at z = 0, and nothing comes out below them (z >= 0: the backdrop). Returns z, in the
// unit of spacing, as fast_marching does. Throws
// Error(usage) for a light that is not a unit vector with l_z > 0.1.
cv::Mat fast_marching_oblique(const cv::Mat& speed, const cv::Mat& mask, const cv::Mat& seeds,
                              const cv::Vec3d& light, double spacing, double max_slope);

}  // namespace shadescan
