#pragma once
// Albedo per material, so that shading S = V / albedo can be read off a Lambertian image.

#include <opencv2/core.hpp>
#include <vector>

#include "pipeline/sfs/materials.hpp"

namespace shadescan {

// value: CV_32F, V = max(b, g, r) / 255 (linear in the shading for a Lambertian paint).
// Shading is continuous across a border between paints on a smooth surface, so the median ratio
// of V across each border gives the ratio of the two albedos wherever the border lies, even on a
// patch that never faces the camera; materials joined by borders are solved together by least
// squares in log space. Each group of joined materials is then scaled so that its `percentile`
// (0..100) of S is 1: a smooth object that rises from its silhouette has a top facing the light.
// A border is read where its shading is steady on both sides, if it is steady along enough of
// it: an occluding rim between two labels of one paint is no albedo ratio.
// soft: soft_silhouette(mask) if the caller has it, else computed here.
// pixel_mean: each pixel of value is the mean of pixel_mean x pixel_mean pixels of the frame
// (color_sfs's work frame), its noise that many times lower: the steadiness test is tightened.
// Returns the albedo of each material in V units (0..1], never 0.
std::vector<double> material_albedo(const cv::Mat& value, const cv::Mat& mask,
                                    const Materials& materials, double percentile,
                                    const cv::Mat& soft = {}, int pixel_mean = 1);

}  // namespace shadescan
