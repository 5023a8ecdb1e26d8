#pragma once
// One frame through the pipeline: a model and its record, or a failure record. Never throws for
// a bad frame: an input the pipeline refuses is an outcome, not a reason to stop the daemon.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "capture/frame.hpp"
#include "pipeline/model.hpp"

namespace shadescan {

struct FrameResult {
  std::unique_ptr<Model> model;  // null when the frame failed
  nlohmann::json record;
  bool ok() const { return model != nullptr; }
};

FrameResult process_frame(const Frame& frame, const Params& params, const std::string& id);

}  // namespace shadescan
