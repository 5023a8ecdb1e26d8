#pragma once
// The whole pipeline: one BGR image in, one mesh with a depth per vertex out.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/paper/cutting.hpp"
#include "pipeline/paper/mesh.hpp"
#include "pipeline/paper/outline.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

struct StageTiming {
  std::string stage;
  double ms = 0;
};

struct Reconstruction {
  cv::Size image_size;
  Outline outline;
  PlanarMesh mesh;
  std::vector<cv::Point> pixels;  // the pixel each vertex was sampled at
  std::vector<cv::Vec3b> color;   // BGR per vertex
  std::vector<double> level;      // intensity level per vertex, before any depth stage
  std::vector<double> depth;      // final depth per vertex
  Clusters clusters;              // empty unless the mode clusters
  double delta = 0;               // the cutting algorithm's delta, Eq. (2)
  std::vector<StageTiming> timings;
  std::vector<std::string> warnings;
  // The backdrop outline's model of the light falling on the scene: the backdrop's brightness at
  // every pixel (CV_32F, grey levels; fall-off and vignetting), empty with any other outline. At
  // the work frame's resolution where work_pixels reduced the frame (pipeline/work_frame.hpp).
  cv::Mat backdrop_light;
  // The lamp's direction as the shading shows it (x right, y down, z towards the camera; unit),
  // and the share of ambient light; set by the modes that estimate them (color-sfs).
  std::optional<cv::Vec3d> light;
  double ambient = 0;
  // work_pixels' factor f (1: none; pipeline/work_frame.hpp): the backdrop outline was found on
  // the frame reduced f times, and the mesh's and the solve's grids are f times coarser.
  int work_factor = 1;
};

// Runs contour (or the given mask), vertices, mesh, then the stages of params.mode.
// `background`, a picture of the empty backdrop (params.background, read by the caller), is the
// backdrop outline's reference when given. Throws Error(usage) for an unknown mode, bad
// parameters or a mask or background of another size than the image, Error(bad_input) for an
// image that is not 8-bit 1/3/4-channel or is empty, Error(no_object) when no object is found.
Reconstruction reconstruct(const cv::Mat& bgr, const Params& params, const cv::Mat& mask = {},
                           const cv::Mat& background = {});

}  // namespace shadescan
