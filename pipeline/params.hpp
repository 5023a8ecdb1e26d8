#pragma once
// Every tunable of the pipeline. Defaults are the paper's (Sintunata & Aoki 2015, Section V);
// the CLI's --set KEY=VALUE and the daemon's [pipeline] table use the same key names.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace shadescan {

struct Params {
  std::string mode = "paper";  // a name from modes.hpp

  // Contour (Section IV-A). outline: "auto" (the mode's), "canny" (the paper's: edges, closed,
  // filled) or "backdrop" (pipeline/backdrop/: what differs from the backdrop in colour).
  std::string outline = "auto";
  double canny_low = 50;
  double canny_high = 150;
  int dilate_iterations = 2;  // 3x3 dilations closing gaps of up to 4 px in the Canny edges
  // Objects kept, largest first; 0 = all. auto_objects: 1 with the canny outline (the paper
  // reconstructs one object), all with the backdrop outline.
  static constexpr int auto_objects = -1;
  int max_objects = auto_objects;
  double min_object_area = 0.005;  // backdrop outline: least object, a fraction of the frame
  // A picture of the empty backdrop for the backdrop outline; "" = measure it from the frame's
  // border. Read by the caller (the pipeline reads no files) and passed to reconstruct().
  std::string background;

  // Vertices (Section IV-B).
  double dp_epsilon = 2.0;  // Douglas-Peucker tolerance, px
  int grid_step = 10;       // interior grid spacing, px

  // Depth (Section IV-D).
  std::string intensity = "auto";  // "auto" (the mode's), "value" (HSV V) or "gray" (RGB grey)
  double depth_scale = 100;        // intensity 0..1 times this is the depth
  // The paper's readings on a real sensor (issue 9, part 4; 0 and 0 are the text to the letter).
  // level_patch: an interior vertex's intensity is the median of the object pixels within this
  // many px (a (2 n + 1)^2 square), so that sensor noise and JPEG do not break the equality the
  // flat-region search tests; outline vertices keep their own pixel, where the patch would reach
  // across the rim. plateau_fringe: a vertex next to a plateau of at least 10 vertices whose
  // level is within this of the plateau's mean level belongs to it (the halo JPEG rings around
  // an edge), so that only the plateau's real border sets its depth.
  int level_patch = 2;
  double plateau_fringe = 5;
  int kmeans_k = 3;
  std::uint64_t kmeans_seed = 1;   // fixed so that one image always gives one model
  int kmeans_samples = 4096;       // object pixels sampled for clustering (cost is per sample)
  std::string cutting = "global";  // "global" (the paper) or "local": a delta per bright region
  double median_radius = 15;       // px, image plane

  // Shape from shading (modes tsai-shah and color-sfs; issue 5).
  int sfs_iterations = 100;            // tsai-shah: Jacobi iterations
  double sfs_min_shading = 0.02;       // S is clamped to [this, 1]: |grad z| <= 50
  int sfs_downsample = 2;              // color-sfs: fast marching on a grid this much coarser
  int sfs_materials = 8;               // color-sfs: most paints told apart by chromaticity
  double sfs_chroma_tolerance = 0.03;  // color-sfs: chromaticity spread within one paint
  double sfs_albedo_percentile = 99;   // color-sfs: this percentile of a paint's S is 1
  double sfs_smooth = 0;               // color-sfs: Gaussian sigma (px) on S against noise; 0 = off
  double sfs_rim_shading = 0.5;        // color-sfs: silhouette pixels darker than this may be rims
  // color-sfs: "estimate" measures the light from the frame (the backdrop's fall-off, the lamp's
  // direction and the ambient share from the rim, or from the shadow the object casts on the
  // backdrop); "camera" takes the paper's lamp at the camera.
  std::string sfs_light = "estimate";
  // color-sfs: "inflation" fuses the shading's depth with the inflated silhouette, as far as the
  // two disagree (sfs/prior_fusion.hpp; the prior is sfs/inflation.hpp's silhouette_prior);
  // "piece" fuses it with inflation() alone, the prior before 2026-12-25; "none" keeps the
  // shading's depth alone.
  std::string sfs_prior = "inflation";

  // The published model (io/model.hpp): the relief as it is, an open surface, or closed into a
  // printable solid: side walls down the outline to a flat back base_depth below the lowest
  // vertex (depth units).
  bool solid = false;
  double base_depth = 5;

  // A frame of more pixels than this is reduced by the least whole factor f that brings it
  // within (pipeline/work_frame.hpp): the backdrop outline is found on the reduced frame and its
  // edge placed on the frame's pixels, and grid_step and sfs_downsample count the reduced frame's
  // pixels (f times the frame's); every other length stays in the frame's pixels, and so does the
  // model. 0 = never reduced, auto_work_pixels = the mode's own (modes.hpp).
  static constexpr std::int64_t auto_work_pixels = -1;
  std::int64_t work_pixels = auto_work_pixels;

  // Input bounds, checked from the image header before any decoding.
  std::int64_t max_pixels = 50'000'000;
};

struct ParamInfo {
  std::string key;
  std::string help;
};

// Keys accepted by set_param, with a line of help each.
const std::vector<ParamInfo>& param_keys();

// Parses `value` for `key` into params. Throws Error(usage) naming the key when the key is unknown
// or the value does not parse or is out of range.
void set_param(Params& params, std::string_view key, std::string_view value);

// Every key with its current value as text, in param_keys() order.
std::vector<std::pair<std::string, std::string>> describe(const Params& params);

// A short stable hex digest of every value, so that records say which parameters made a model.
std::string params_hash(const Params& params);

}  // namespace shadescan
