#pragma once
// The `color-sfs` mode's shape from shading: paints from chromaticity, albedo per paint, shading
// S = V / albedo, and the surface from |grad z| = sqrt(1 / S^2 - 1), the Lambertian law with the
// light at the camera (Sintunata & Aoki's assumptions), solved by fast marching from the
// silhouette with z = 0 on the contour.

#include <opencv2/core.hpp>
#include <vector>

#include "pipeline/params.hpp"
#include "pipeline/sfs/light_estimate.hpp"
#include "pipeline/sfs/materials.hpp"

namespace shadescan {

struct ShadingDepth {
  cv::Mat depth;    // CV_32F, px (the unit of x and y: the model comes out in true proportion)
  cv::Mat shading;  // CV_32F, S in [sfs_min_shading, 1] inside the mask, 1 outside
  Materials materials;
  std::vector<double> albedo;  // per material, V units (over the objects it lies on, by pixels)
  LightEstimate light;         // samples == 0: none made
  double shading_share = 1;    // of the shading's depth in `depth` (prior_fusion.hpp); 1: alone
};

// S = V / albedo(label), clamped to [min_shading, 1]: a black pixel gets the steepest slope
// allowed rather than an infinite one, an over-bright one lies flat.
cv::Mat shading_image(const cv::Mat& value, const cv::Mat& mask, const Materials& materials,
                      const std::vector<double>& albedo, double min_shading);

// Where the silhouette is an occluding rim, the surface turns away from the light: S at the rim
// pixel is low (below rim_shading) and rises like the square root of the distance inwards (at
// least 1.5 times higher 3 px in). There z = 0 holds, and the backdrop pixel beyond is a seed.
// Elsewhere the object ends in a cliff of unknown height (a plate's edge, a vase cut off at its
// mouth): no seed, so that no false z = 0 is propagated inwards. A connected part of the mask
// with no rim at all (a plate), or rim along less than a tenth of its outline, is seeded all
// round, fixing its free offset.
// distance: distance_inside(mask) if the caller has it already, else computed here.
// Under a lamp off the axis (light, with soft = soft_silhouette(mask) for the outline's normals)
// shading is n . L, and a rim pixel reads the lamp's part in the image plane, n_out . L, on top:
// that part is taken off and the rest divided by l_z before the test, read at the darkest border
// pixel around; an outline turned away from the lamp and still dark 3 px in lies in the
// attached shadow and is a rim too.
// bgr: the picture the shading was read from (CV_8UC3, the mask's size; ignored else): a border
// pixel beside a darker pixel of another colour (the backdrop in a cast shadow) may be mixing the
// two, and is judged from the ring 2 px in instead (a rim still rises from there by 1.2 times).
// Each border pixel's decision is then the majority of its own and its 3 neighbours' either side
// along the outline.
cv::Mat rim_seeds(const cv::Mat& shading, const cv::Mat& mask, double rim_shading,
                  const cv::Mat& distance = {}, const cv::Vec3d& light = {0, 0, 1},
                  const cv::Mat& soft = {}, const cv::Mat& bgr = {});

// CV_32F: each object pixel's Euclidean distance to the nearest backdrop pixel, px.
cv::Mat distance_inside(const cv::Mat& mask);

// A paint too dark for 8-bit shading (albedo < 0.08), and any pixel below 20 of 255 more than
// 3 px inside the silhouette, takes the shading of its surroundings.
// The whole solve on bgr (CV_8UC3) inside mask, on every params.sfs_downsample-th pixel (the
// middle one of each cell, not an average of the cell: averaging would mix a rim with the
// backdrop).
// light_field: the backdrop's brightness at every pixel (Reconstruction::backdrop_light), by
// which V is divided before anything else, of bgr's size or of a work frame's covering it;
// empty: the light is taken as even.
// pixel_mean, edge: on a frame whose outline was found reduced pixel_mean times (work_frame.hpp),
// each grid pixel is the mean of the pixel_mean x pixel_mean pixels about the middle one that lie
// on its side of the outline, `edge` (CV_8U, bgr's size, non-zero = object), as the work frame's
// pixel is but for the backdrop it mixes in: sensor noise pixel_mean times lower (the 31 scenes
// of kiosk draw 0 at 1920x1080, mean NRMSE 0.157 from the middle pixel alone, 0.155 so). 1: the
// middle pixel alone, edge unused.
ShadingDepth color_sfs(const cv::Mat& bgr, const cv::Mat& mask, const Params& params,
                       const cv::Mat& light_field = {}, int pixel_mean = 1,
                       const cv::Mat& edge = {});

// Bilinear sample of a grid depth map at pixel p of the full-resolution image.
double sample_depth(const cv::Mat& depth, cv::Point p, int downsample);

// The grid cell's value (e.g. a material label) at pixel p of the full-resolution image: the
// grid holds every `downsample`-th pixel, so p must be mapped onto it, never used as is.
unsigned char sample_label(const cv::Mat& label, cv::Point p, int downsample);

}  // namespace shadescan
