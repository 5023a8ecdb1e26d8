#pragma once
// The lamp as the silhouette shows it. Where the outline is an occluding rim the surface normal
// lies in the image plane, along the outline's outward normal, so the rim's shading is
// S = ambient + (1 - ambient) max(0, n . L) with n known: the bright side of the rim points
// towards the lamp, the dark side reads the ambient light alone. A kiosk lamp is off the lens
// axis and the room adds light from everywhere; the eikonal solve assumes neither.

#include <opencv2/core.hpp>

#include "pipeline/sfs/cast_shadow.hpp"

namespace shadescan {

struct LightEstimate {
  cv::Vec3d direction{0, 0, 1};  // unit; x right, y down, z towards the camera
  double ambient = 0;            // share of S that comes from everywhere, 0..0.9
  int samples = 0;      // rim (or cliff) pixels the fit kept; 0: no estimate (direction on axis)
  double residual = 0;  // RMS of S about the fit on those pixels
};

// A lamp whose fit leaves a larger residual than this is too rough to solve by (color_sfs.cpp
// says why 0.1): reported, not used.
inline constexpr double kRoughestLightFit = 0.1;

// shading: S = V / albedo (CV_32F, the paint's brightest point 1); mask: the object (CV_8U);
// inside_by: distance_inside(mask). Cliffs (a plate's edge, where S is the face's) and pixels at
// the frame's edge are outliers of the rim's law and are trimmed from the fit. soft:
// soft_silhouette(mask) if the caller has it, else computed here.
// An outline that shows no rim (mostly cliffs, or S rising too slowly for a rim) is read as a
// cliff of one slant all round instead, whose S varies with the lamp's azimuth: the estimate
// then has no ambient share, and `residual` is that sinusoid's.
// shadow: the object's cast shadow (read_cast_shadow), if one was seen on one side of it. The
// outline that shows no rim is then read under the shadow's azimuth and ambient share, which gives
// the tilt of a face facing the camera too (a plate, whose edge alone says nothing of the lamp);
// and a rim fit whose ambient share the shadow's darkness rules out is read so instead.
// first_pixel_blurred: the grid samples the frame's own pixels (not a reduced frame's means), so
// that the lens's blur and JPEG's chroma reach the outline's first grid pixel: a cliff is then
// also told by its S 2 and 5 px in. Where only such cliffs make the outline mostly cliffs, its
// lamp is taken only if it fits to kRoughestLightFit; else the rims' fit is.
LightEstimate estimate_light(const cv::Mat& shading, const cv::Mat& mask, const cv::Mat& inside_by,
                             const cv::Mat& soft = {}, const CastShadow& shadow = {},
                             bool first_pixel_blurred = false);

}  // namespace shadescan
