#include "eval/runner.hpp"

#include <numbers>

#include <cmath>
#include "base/text.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "eval/footprint.hpp"
#include "eval/scanned.hpp"
#include "pipeline/modes.hpp"
#include "synth/capture.hpp"
#include "synth/surface.hpp"

namespace shadescan::eval {
namespace {

int objects_in(const cv::Mat& mask) {
  cv::Mat labels;
  return cv::connectedComponents(mask, labels, 8) - 1;  // label 0 is the backdrop
}

// An analytic scene (synth) or a scanned one (eval/scanned.hpp).
synth::Scene make_any_scene(const std::string& name, const synth::SceneOptions& options) {
  if (const ScannedScene* scanned = find_scanned(name))
    return make_scanned_scene(*scanned, options);
  return synth::make_scene(name, options);
}

}  // namespace

std::vector<std::string> default_scenes() {
  std::vector<std::string> out = synth::scene_names();
  if (mesh_directory()) {
    for (const auto& s : scanned_scenes()) out.push_back(s.name);
  }
  return out;
}

std::vector<double> true_depth_at(const synth::Scene& scene, const Reconstruction& r) {
  std::vector<double> out;
  out.reserve(r.pixels.size());
  for (const auto& q : r.pixels) out.push_back(scene.depth.at<float>(q));
  return out;
}

void check_names(const EvalOptions& options) {
  for (const auto& m : options.modes) find_mode(m);
  const auto& known = synth::scene_names();
  for (const auto& s : options.scenes) {
    if (std::find(known.begin(), known.end(), s) == known.end() && !find_scanned(s)) {
      std::vector<std::string> all = known;
      for (const auto& scanned : scanned_scenes()) all.push_back(scanned.name);
      throw Error(ErrorKind::usage, "unknown scene '" + s + "' (known: " + join(all) + ")");
    }
    if (find_scanned(s) && !mesh_directory())
      throw Error(ErrorKind::usage, "scene '" + s + "' needs the scanned meshes: install " +
                                        "libcgal-demo or set SHADESCAN_MESHES");
  }
  if (options.captures.empty()) throw Error(ErrorKind::usage, "no capture to evaluate");
  for (const auto& c : options.captures) {
    if (c != "clean" && c != "kiosk")
      throw Error(ErrorKind::usage, "unknown capture '" + c + "' (known: clean, kiosk)");
  }
  (void)synth::without(synth::KioskCapture{}, options.kiosk_off);  // names an unknown part
  if (options.neutral != 0) {
    synth::check_paper_share(options.neutral);
    for (const auto& c : options.captures)
      if (c != "kiosk")
        throw Error(ErrorKind::usage, "a paper-colour share applies to kiosk captures only");
  }
  synth::SceneOptions probe;
  probe.size = options.size;
  probe.noise_sigma = options.noise_sigma;
  probe.jpeg_quality = options.jpeg_quality;
  synth::check_options(probe);
}

std::vector<EvalRow> run_eval(const EvalOptions& options) {
  check_names(options);
  const std::vector<std::string> scenes =
      options.scenes.empty() ? default_scenes() : options.scenes;
  std::vector<std::string> mode_names = options.modes;
  if (mode_names.empty()) {
    for (const auto& m : modes()) mode_names.push_back(m.name);
  }

  std::vector<EvalRow> rows;
  synth::SceneOptions scene_options;
  scene_options.size = options.size;
  scene_options.noise_sigma = options.noise_sigma;
  scene_options.jpeg_quality = options.jpeg_quality;
  for (const auto& name : scenes) {
    const synth::Scene clean = make_any_scene(name, scene_options);
    for (const auto& capture : options.captures) {
      const synth::KioskCapture kiosk =
          synth::without(synth::kiosk_for(name, options.kiosk_variant), options.kiosk_off);
      synth::Scene scene = clean;
      if (capture == "kiosk")
        scene = synth::kiosk_capture(
            options.neutral > 0 ? synth::in_paper_colour(clean, kiosk, options.neutral) : clean,
            kiosk);
      const cv::Vec3d lamp = capture == "kiosk" ? synth::lamp_direction(kiosk) : cv::Vec3d(0, 0, 1);
      if (capture != "clean")
        scene.name += "-" + capture;  // e.g. renders/vase-kiosk-value-front.png
      if (options.on_scene) options.on_scene(scene);
      for (const auto& mode : mode_names) {
        EvalRow row;
        row.scene = name;
        row.mode = mode;
        row.capture = capture;
        Params params = options.params;
        params.mode = mode;
        // The canny outline keeps the largest few: told how many there are, as the paper's
        // one-object setting would be set by hand. The backdrop outline finds them itself.
        if (params.max_objects == Params::auto_objects && resolve_params(params).outline == "canny")
          params.max_objects = std::max(1, objects_in(scene.mask));
        try {
          const Reconstruction r = reconstruct(scene.image, params);
          row.agreement = agreement(r.depth, true_depth_at(scene, r));
          row.vertices = r.depth.size();
          row.iou = footprint_iou(r, scene.mask);
          if (r.light)
            row.lamp_error_deg =
                std::acos(std::clamp(r.light->dot(lamp), -1.0, 1.0)) * 180 / std::numbers::pi;
          for (const auto& t : r.timings) row.ms += t.ms;
          if (options.on_result) options.on_result(scene, mode, r);
        } catch (const Error& e) {
          if (e.kind() == ErrorKind::io) throw;  // the caller's disk, not the mode, failed
          constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
          row.agreement = {kNaN, kNaN, 0};
          row.error = e.what();
        }
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

}  // namespace shadescan::eval
