#pragma once
// The benchmark's results as text: a Markdown table for people, CSV for scripts.

#include <filesystem>
#include <string>
#include <vector>

#include "eval/runner.hpp"

namespace shadescan::eval {

// The scenes with an analytic surface named in issue 5's target (sphere on plate, lettered dome,
// vase); the table gives their mean NRMSE separately.
const std::vector<std::string>& analytic_scenes();

// Scenes down, modes across (each mode once per capture, side by side, when the rows have more
// than one), "NRMSE (r) / IoU" in each cell (r the correlation, IoU the footprint's; " / IoU"
// left out when there is none); then the mean NRMSE over the analytic scenes, over the scanned
// scenes of the tuning set and of the held-out set (eval/scanned.hpp), and over all scenes,
// the mean footprint IoU, and the mean pipeline time per frame.
std::string markdown_table(const std::vector<EvalRow>& rows);

// scene,mode,nrmse,correlation,vertices,ms,error,capture,iou with a header line.
std::string csv_table(const std::vector<EvalRow>& rows);

// Writes through a temporary file renamed into place. Throws Error(io).
void write_text_file(const std::filesystem::path& path, const std::string& text);

// The modes and scenes of rows, in first-seen order.
std::vector<std::string> modes_of(const std::vector<EvalRow>& rows);
std::vector<std::string> scenes_of(const std::vector<EvalRow>& rows);

// The mean NRMSE of a mode over the given scenes pictured by `capture`; NaN if any is missing or
// failed.
double mean_nrmse(const std::vector<EvalRow>& rows, const std::string& mode,
                  const std::vector<std::string>& scenes, const std::string& capture = "clean");

}  // namespace shadescan::eval
