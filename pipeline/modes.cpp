#include "modes.hpp"

#include "cutting.hpp"
#include "error.hpp"
#include "flat_regions.hpp"
#include "median_smooth.hpp"
#include "reconstruct.hpp"

namespace shadescan {
namespace {

// reconstruct() resolves params.intensity to "value" or "gray" before the stages run.
void intensity_stage(const cv::Mat& bgr, const Params& params, Reconstruction& r) {
  r.pixels = sample_pixels(r.outline.mask, r.mesh.points);
  r.color = sample_colors(bgr, r.pixels);
  r.level = sample_levels(bgr, r.pixels, parse_intensity(params.intensity), params.depth_scale);
  r.depth = r.level;
}

void flat_regions_stage(const cv::Mat&, const Params&, Reconstruction& r) {
  r.depth = flat_regions(r.mesh, r.depth);
}

void cutting_stage(const cv::Mat& bgr, const Params& params, Reconstruction& r) {
  r.clusters = cluster_colors(bgr, r.outline.mask, r.color, params,
                              parse_intensity(params.intensity));
  const int brightest = r.clusters.brightest();
  // Delta is measured on the depths as the earlier stages left them (after the flat-region
  // search), the order of Section IV-D.
  r.delta = cutting_delta(r.mesh.edges, r.depth, r.clusters.label, brightest);
  lower_cluster(r.depth, r.clusters.label, brightest, r.delta);
}

void median_smooth_stage(const cv::Mat&, const Params& params, Reconstruction& r) {
  r.depth = median_smooth(r.mesh.points, r.depth, params.median_radius);
}

constexpr Stage kIntensity{"intensity", intensity_stage};
constexpr Stage kFlatRegions{"flat_regions", flat_regions_stage};
constexpr Stage kCutting{"cutting", cutting_stage};
constexpr Stage kMedianSmooth{"median_smooth", median_smooth_stage};

}  // namespace

const std::vector<Mode>& modes() {
  static const std::vector<Mode> all = {
      {"paper", "Sintunata & Aoki 2015: HSV V, flat-region search, cutting, median smoothing",
       IntensityKind::value, {kIntensity, kFlatRegions, kCutting, kMedianSmooth}},
      {"value", "HSV V as depth, nothing else (the paper's Fig. 5)", IntensityKind::value,
       {kIntensity}},
      {"gray", "RGB grey as depth, nothing else (Eq. 1 on the grey image)", IntensityKind::gray,
       {kIntensity}},
  };
  return all;
}

const Mode& find_mode(std::string_view name) {
  std::string known;
  for (const auto& m : modes()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw Error(ErrorKind::usage, "unknown mode '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace shadescan
