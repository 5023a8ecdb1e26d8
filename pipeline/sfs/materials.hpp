#pragma once
// Materials from colour: clusters of chromaticity (b, g, r) / (b + g + r), which a Lambertian
// surface keeps under any shading, so that a cluster is a paint rather than a light level (the
// paper's k-means clusters V-coloured pixels, which mixes the two).

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace shadescan {

struct Materials {
  cv::Mat label;                  // CV_8U per pixel, material index; 0 outside the mask
  std::vector<cv::Vec2f> chroma;  // per material: (b, g) / (b + g + r) of its centre
  std::vector<int> pixels;        // per material: object pixels labelled with it
  // The stopping rule was met (99.5 % of the samples within the tolerance) before the most
  // paints allowed: false on most kiosk frames, whose colours no k fits.
  bool settled = false;
};

struct MaterialOptions {
  int max_materials = 8;
  double tolerance = 0.03;  // chromaticity distance a material's pixels stay within
  int samples = 4096;       // object pixels sampled on a grid for the clustering
  std::uint64_t seed = 1;
  // Each k tried on a quarter of the samples first, and on all of them only when it may pass:
  // false tries every k on all (the answer the preview must agree with, for tests).
  bool preview = true;
};

// (b, g) / (b + g + r) of a pixel, +1 per channel: black stays defined (it maps to grey) and real
// colours hardly move.
inline cv::Vec2f chromaticity(const cv::Vec3b& c) {
  const float sum = static_cast<float>(c[0]) + c[1] + c[2] + 3.0f;
  return {(c[0] + 1.0f) / sum, (c[1] + 1.0f) / sum};
}

// k-means on the chromaticity of sampled object pixels bright enough for their chromaticity to
// mean something, with k grown from 1 until 99.5 % of the samples lie within `tolerance` of their
// centre (or k = max_materials): the number of paints is not known in advance. Every object
// pixel then takes the nearest centre; dark pixels too, whose colour is mostly noise, which
// matters little since their shading is near 0 whatever their albedo.
Materials segment_materials(const cv::Mat& bgr, const cv::Mat& mask,
                            const MaterialOptions& options);

// Each material apart on each 8-connected part of the mask: material c on part o becomes
// o * k + c (k materials), its chromaticity c's. Objects lying apart share no shading, and an
// albedo solved across the borders of a material on both would join them: through a kiosk camera
// greyish pixels on both (colours between a paint's and white, as the outlines' mixed pixels and
// the highlights are) make "paints" of their own, whose borders chained a green sphere's paint
// to a blue ellipsoid's, and the sphere's top was scaled by the ellipsoid's (two-objects at
// 1920x1080, kiosk draw 1: the sphere's S at most 0.5, its height 1.65 times its radius). With
// more parts than a label can number (k x parts > 255), unchanged.
Materials split_by_object(const Materials& materials, const cv::Mat& mask);

// The albedo of each of k materials from that of its pieces (albedo, one per material of
// `split`, as split_by_object numbered them), weighted by their pixels: one per paint, for the
// record's clusters.
std::vector<double> mean_over_objects(const std::vector<double>& albedo, const Materials& split,
                                      std::size_t k);

}  // namespace shadescan
