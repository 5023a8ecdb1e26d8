#include "pipeline/modes.hpp"

#include <algorithm>
#include <numeric>

#include "base/error.hpp"
#include "base/text.hpp"
#include "pipeline/paper/cutting.hpp"
#include "pipeline/paper/flat_regions.hpp"
#include "pipeline/paper/median_smooth.hpp"
#include "pipeline/paper/mesh_boundary.hpp"
#include "pipeline/pixel_values.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/sfs/color_sfs.hpp"
#include "pipeline/sfs/inflation.hpp"
#include "pipeline/sfs/tsai_shah.hpp"

namespace shadescan {
namespace {

// reconstruct() resolves params.intensity to "value" or "gray" before the stages run.
void intensity_stage(const cv::Mat& bgr, const Params& params, Reconstruction& r) {
  r.pixels = sample_pixels(pixels_read(r.outline), r.mesh.points);
  r.color = sample_colors(bgr, r.pixels);
  r.level = sample_levels(bgr, r.pixels, parse_intensity(params.intensity), params.depth_scale);
  r.depth = r.level;
}

// The paper's reading, made to hold on a real sensor (Params::level_patch): interior vertices
// read a patch's median, which keeps a step edge where a mean would smear the rim into the flat
// region beside it; outline vertices read their own pixel, as the patch would reach across it.
void paper_intensity_stage(const cv::Mat& bgr, const Params& params, Reconstruction& r) {
  intensity_stage(bgr, params, r);
  if (params.level_patch <= 0) return;
  std::vector<char> interior = boundary_vertices(r.mesh);
  for (auto& v : interior) v = !v;
  r.level = sample_levels_median(bgr, pixels_read(r.outline), r.pixels, interior,
                                 parse_intensity(params.intensity), params.depth_scale,
                                 params.level_patch);
  r.depth = r.level;
}

void flat_regions_stage(const cv::Mat&, const Params& params, Reconstruction& r) {
  r.depth = flat_regions(r.mesh, r.depth, params.plateau_fringe);
}

void cutting_stage(const cv::Mat& bgr, const Params& params, Reconstruction& r) {
  r.clusters = cluster_colors(bgr, pixels_read(r.outline), r.color, params,
                              parse_intensity(params.intensity));
  const int brightest = r.clusters.brightest();
  // Delta is measured on the depths as the earlier stages left them (after the flat-region
  // search), the order of Section IV-D.
  r.delta = cutting_delta(r.mesh.edges, r.depth, r.clusters.label, brightest);
  if (params.cutting == "local") {
    const auto local = cutting_delta_local(r.mesh.edges, r.depth, r.clusters.label, brightest);
    for (std::size_t v = 0; v < r.depth.size(); ++v) r.depth[v] -= local[v];
  } else {
    lower_cluster(r.depth, r.clusters.label, brightest, r.delta);
  }
}

void median_smooth_stage(const cv::Mat&, const Params& params, Reconstruction& r) {
  r.depth = median_smooth(r.mesh.points, r.depth, params.median_radius);
}

// Tsai & Shah assume one albedo: the object's brightest V is taken as albedo 1.
void tsai_shah_stage(const cv::Mat& bgr, const Params& params, Reconstruction& r) {
  cv::Mat v = value_image(bgr);
  double top = 0;
  cv::minMaxLoc(v, nullptr, &top, nullptr, nullptr, pixels_read(r.outline));
  if (top > 0) v /= top;
  const cv::Mat z = tsai_shah(v, pixels_read(r.outline), params.sfs_iterations);
  for (std::size_t i = 0; i < r.pixels.size(); ++i) r.depth[i] = z.at<float>(r.pixels[i]);
}

void color_sfs_stage(const cv::Mat& bgr, const Params& params, Reconstruction& r) {
  const ShadingDepth sfs = color_sfs(bgr, pixels_read(r.outline), params, r.backdrop_light,
                                     r.work_factor, r.outline.mask);
  if (sfs.light.samples > 0) {
    r.light = sfs.light.direction;
    r.ambient = sfs.light.ambient;
  }
  for (std::size_t i = 0; i < r.pixels.size(); ++i) {
    r.depth[i] = sample_depth(sfs.depth, r.pixels[i], params.sfs_downsample);
  }
  // Materials are reported as clusters, ranked darkest to brightest albedo like the paper's.
  const int k = static_cast<int>(sfs.albedo.size());
  std::vector<int> order(static_cast<std::size_t>(k)), rank_of(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return sfs.albedo[a] < sfs.albedo[b]; });
  r.clusters = {};
  for (int i = 0; i < k; ++i) {
    rank_of[order[i]] = i;
    r.clusters.sizes.push_back(sfs.materials.pixels[order[i]]);
    r.clusters.mean_intensity.push_back(sfs.albedo[order[i]] * params.depth_scale);
  }
  for (const auto& q : r.pixels) {
    r.clusters.label.push_back(
        rank_of[sample_label(sfs.materials.label, q, params.sfs_downsample)]);
  }
}

// The silhouette prior alone: the baseline a shading mode must beat on self-occluding bodies.
void inflation_stage(const cv::Mat&, const Params&, Reconstruction& r) {
  const cv::Mat inside_by = distance_inside(pixels_read(r.outline));
  const cv::Mat z = inflation(pixels_read(r.outline), inside_by);
  for (std::size_t i = 0; i < r.pixels.size(); ++i) r.depth[i] = z.at<float>(r.pixels[i]);
}

constexpr std::int64_t kBackdropWorkPixels = 640 * 480;

constexpr Stage kIntensity{"intensity", intensity_stage};
constexpr Stage kInflation{"inflation", inflation_stage};
constexpr Stage kPaperIntensity{"intensity", paper_intensity_stage};
constexpr Stage kFlatRegions{"flat_regions", flat_regions_stage};
constexpr Stage kCutting{"cutting", cutting_stage};
constexpr Stage kMedianSmooth{"median_smooth", median_smooth_stage};
constexpr Stage kTsaiShah{"tsai_shah", tsai_shah_stage};
constexpr Stage kColorSfs{"color_sfs", color_sfs_stage};

}  // namespace

const std::vector<Mode>& modes() {
  static const std::vector<Mode> all = {
      {"paper",
       "Sintunata & Aoki 2015: HSV V, flat-region search, cutting, median smoothing",
       IntensityKind::value,
       "canny",
       {kPaperIntensity, kFlatRegions, kCutting, kMedianSmooth}},
      {"value",
       "HSV V as depth, nothing else (the paper's Fig. 5)",
       IntensityKind::value,
       "canny",
       {kIntensity}},
      {"gray",
       "RGB grey as depth, nothing else (Eq. 1 on the grey image)",
       IntensityKind::gray,
       "canny",
       {kIntensity}},
      {"tsai-shah",
       "Tsai & Shah 1994: linear approximation of the reflectance, light at the camera, one "
       "albedo (sfs_iterations)",
       IntensityKind::value,
       "canny",
       {kIntensity, kTsaiShah}},
      {"color-sfs",
       "paints by chromaticity, shading = V / paint albedo corrected for the light measured from "
       "the frame (sfs_light), eikonal |grad z| = sqrt(1/S^2 - 1) by fast marching from the "
       "silhouette (depth in px), fused with the inflated silhouette (sfs_prior)",
       IntensityKind::value,
       "backdrop",
       {kIntensity, kColorSfs},
       kBackdropWorkPixels},
      {"inflation",
       "the silhouette inflated to a round body, z = sqrt(d (2R - d)) (Teddy); no shading",
       IntensityKind::value,
       "backdrop",
       {kIntensity, kInflation},
       kBackdropWorkPixels},
  };
  return all;
}

std::vector<std::string> mode_names() {
  std::vector<std::string> names;
  for (const auto& m : modes()) names.push_back(m.name);
  return names;
}

Params resolve_params(const Params& params) {
  const Mode& mode = find_mode(params.mode);
  Params p = params;
  if (p.intensity == "auto")
    p.intensity = mode.intensity == IntensityKind::value ? "value" : "gray";
  if (p.outline == "auto") p.outline = mode.outline;
  if (p.max_objects == Params::auto_objects) p.max_objects = p.outline == "backdrop" ? 0 : 1;
  if (p.work_pixels == Params::auto_work_pixels) p.work_pixels = mode.work_pixels;
  return p;
}

const Mode& find_mode(std::string_view name) {
  for (const auto& m : modes()) {
    if (m.name == name) return m;
  }
  throw Error(ErrorKind::usage,
              "unknown mode '" + std::string(name) + "' (known: " + join(mode_names()) + ")");
}

}  // namespace shadescan
