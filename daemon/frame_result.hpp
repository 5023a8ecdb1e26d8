#pragma once
// What became of one frame, as typed facts: the daemon decides and counts from these fields, and
// the spool alone turns them into the JSON record (record.hpp).

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "capture/frame.hpp"
#include "io/model.hpp"
#include "pipeline/reconstruct.hpp"

namespace shadescan {

struct FrameResult {
  std::string id;     // frame_id(): "<UTC capture time>-<content key or sequence>"
  std::string input;  // the frame's origin
  std::uint64_t frame = 0;
  std::chrono::system_clock::time_point captured_at;
  std::string mode;
  std::string params_hash;

  std::unique_ptr<Model> model;  // null when the frame failed
  std::size_t vertices = 0;
  std::size_t faces = 0;
  double delta = 0;                  // the cutting algorithm's delta, Eq. (2)
  std::vector<StageTiming> timings;  // per stage, then build_model
  std::vector<std::string> warnings;
  std::vector<ObjectSummary> objects;  // each its own connected mesh, largest first
  std::optional<cv::Vec3d> light;      // the lamp's direction, when the mode estimated it
  double ambient = 0;                  // and the ambient share of the light
  // What the outline was found on and the grids count: the frame reduced this many times
  // (pipeline/work_frame.hpp); 1 for a frame within work_pixels.
  int work_factor = 1;

  std::optional<ErrorKind> error_kind;  // set exactly when the frame failed
  std::string error;

  bool ok() const { return model != nullptr; }
};

// One frame through the pipeline: a model, or a failure. Never throws for a bad frame: an input
// the pipeline refuses is an outcome, not a reason to stop the daemon.
FrameResult process_frame(const Frame& frame, const Params& params, const std::string& id,
                          const cv::Mat& background = {});

}  // namespace shadescan
