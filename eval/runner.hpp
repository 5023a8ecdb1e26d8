#pragma once
// The benchmark: every mode on every ground-truth scene, scored against the true depth.

#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "eval/metrics.hpp"
#include "pipeline/params.hpp"
#include "pipeline/reconstruct.hpp"
#include "synth/scene.hpp"

namespace shadescan::eval {

struct EvalRow {
  std::string scene;
  std::string mode;
  Agreement agreement;  // NaNs when the mode failed
  double ms = 0;        // the pipeline's stage timings summed
  std::size_t vertices = 0;
  std::string error;              // why the mode failed on this scene; empty when it did not
  std::string capture = "clean";  // "clean" (the paper's conditions) or "kiosk" (synth/capture.hpp)
  double iou = std::numeric_limits<double>::quiet_NaN();  // footprint against the true mask
  // Angle between the lamp the mode estimated (Reconstruction::light) and the true one (the
  // camera's axis for clean pictures), degrees; NaN when the mode made no estimate.
  double lamp_error_deg = std::numeric_limits<double>::quiet_NaN();
};

struct EvalOptions {
  std::vector<std::string> scenes;  // empty = default_scenes()
  std::vector<std::string> modes;   // empty = every mode
  cv::Size size{640, 480};
  double noise_sigma = 0;  // Gaussian noise on the clean pictures, grey levels (truth stays exact)
  int jpeg_quality = 0;    // JPEG after the noise on the clean pictures, 1..100; 0 = none
  // How each scene is pictured: "clean", "kiosk" (synth::kiosk_capture under
  // synth::kiosk_for(scene)), or both, each a row of its own.
  std::vector<std::string> captures{"clean"};
  int kiosk_variant = 0;  // synth::kiosk_for's variant: 0 the benchmark's, others held out
  std::vector<std::string> kiosk_off;  // synth::kiosk_part_names() switched off in every kiosk
  // > 0: every object of the kiosk captures painted in the paper's colour times this share
  // (synth::in_paper_colour); kiosk captures only.
  double neutral = 0;
  Params params;  // every run starts from these; mode (and max_objects, see run_eval) per run
  // Called with each picture before its modes run, e.g. to save it.
  std::function<void(const synth::Scene&)> on_scene;
  // Called after each successful run, e.g. to save a picture of the model.
  std::function<void(const synth::Scene&, const std::string& mode, const Reconstruction&)>
      on_result;
};

// The analytic scenes (synth::scene_names()), then the scanned ones (eval/scanned.hpp) when
// their meshes are installed.
std::vector<std::string> default_scenes();

// Throws Error(usage) naming the first unknown scene, mode or capture, or a scanned scene whose
// meshes are not installed; run_eval calls it first.
void check_names(const EvalOptions& options);

// Each scene is reconstructed from its picture alone (the contour finds the object, as in a real
// frame), with max_objects = the number of objects in its true mask for the canny outline when
// params.max_objects is auto (the backdrop outline finds them all itself); the depth of each vertex
// is compared with the true depth at the pixel it was sampled at. Throws Error(usage) for an
// unknown scene or mode before any work; a mode failing on a scene (no object found, ...) is a row
// with its error, not an exception.
std::vector<EvalRow> run_eval(const EvalOptions& options);

// The true depth at each vertex's pixel.
std::vector<double> true_depth_at(const synth::Scene& scene, const Reconstruction& r);

}  // namespace shadescan::eval
