#pragma once
// The benchmark as a picture: NRMSE bars grouped by scene, one colour per mode.

#include <opencv2/core.hpp>
#include <vector>

#include "eval/runner.hpp"

namespace shadescan::eval {

// A BGR chart with axis, grid, scene names and a legend; failed runs show no bar and an "x".
cv::Mat bar_chart(const std::vector<EvalRow>& rows);

}  // namespace shadescan::eval
