#pragma once
// A mode is a named list of depth stages run after the mesh is built; adding a mode is adding a
// list, not another code path through reconstruct().

#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/paper/intensity.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

struct Reconstruction;

using StageFn = void (*)(const cv::Mat& bgr, const Params& params, Reconstruction& r);

struct Stage {
  const char* name;  // as reported in timings ("flat_regions", ...)
  StageFn run;
};

struct Mode {
  std::string name;
  std::string summary;
  IntensityKind intensity;  // used unless params.intensity names one
  const char* outline;      // "canny" or "backdrop", used unless params.outline names one
  std::vector<Stage> stages;
  // Params::work_pixels when it is auto: the paper's modes work on every pixel of the frame, as
  // the paper does; the backdrop's modes on at most a 640x480 frame, which keeps a 1080p frame
  // within its budget (README.md, Performance) and gives the solve the scale it was tuned at.
  std::int64_t work_pixels = 0;
};

const std::vector<Mode>& modes();
std::vector<std::string> mode_names();
const Mode& find_mode(std::string_view name);  // throws Error(usage) listing the known modes

// params with every "auto" resolved for its mode: intensity, outline, max_objects, work_pixels.
Params resolve_params(const Params& params);

}  // namespace shadescan
