#include "pipeline/reconstruct.hpp"

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <string>

#include "base/error.hpp"
#include "pipeline/backdrop/backdrop_outline.hpp"
#include "pipeline/modes.hpp"
#include "pipeline/paper/vertices.hpp"
#include "pipeline/work_frame.hpp"

namespace shadescan {
namespace {

// Below this mean level (of 255) a frame is black: sensor noise on a dark frame, nothing lit.
constexpr double black_frame_level = 8.0;

class StageClock {
 public:
  explicit StageClock(std::vector<StageTiming>& out) : out_(out) {}
  void lap(const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    out_.push_back({stage, std::chrono::duration<double, std::milli>(now - last_).count()});
    last_ = now;
  }

 private:
  std::vector<StageTiming>& out_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

cv::Mat as_bgr8(const cv::Mat& image) {
  if (image.empty()) throw Error(ErrorKind::bad_input, "the image is empty");
  if (image.depth() != CV_8U) throw Error(ErrorKind::bad_input, "the image is not 8-bit");
  switch (image.channels()) {
    case 3:
      return image;
    case 1: {
      cv::Mat out;
      cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
      return out;
    }
    case 4: {
      cv::Mat out;
      cv::cvtColor(image, out, cv::COLOR_BGRA2BGR);
      return out;
    }
    default:
      throw Error(ErrorKind::bad_input, "the image has an unsupported channel count");
  }
}

}  // namespace

Reconstruction reconstruct(const cv::Mat& input, const Params& params, const cv::Mat& mask,
                           const cv::Mat& background) {
  const Mode& mode = find_mode(params.mode);
  const Params effective = resolve_params(params);
  const cv::Mat bgr = as_bgr8(input);
  const auto size_text = [](const cv::Mat& m) {
    return std::to_string(m.cols) + "x" + std::to_string(m.rows);
  };
  if (!mask.empty() && mask.size() != bgr.size()) {
    throw Error(ErrorKind::usage,
                "the mask is " + size_text(mask) + " but the image is " + size_text(bgr));
  }
  if (!background.empty() && background.size() != bgr.size()) {
    throw Error(ErrorKind::usage, "the background is " + size_text(background) +
                                      " but the image is " + size_text(bgr));
  }

  Reconstruction r;
  r.image_size = bgr.size();
  StageClock clock(r.timings);
  const int f = work_factor(bgr.size(), effective.work_pixels);
  r.work_factor = f;

  if (!mask.empty()) {
    r.outline = outline_from_mask(mask, effective);
  } else if (effective.outline == "backdrop" && bgr.cols / f >= 16 && bgr.rows / f >= 16) {
    // Found on the work frame, its edge then placed on the frame's pixels.
    const cv::Mat work = reduce_frame(bgr, f);
    const BackdropModel backdrop =
        background.empty() ? backdrop_from_border(work)
                           : backdrop_from_reference(reduce_frame(as_bgr8(background), f), work);
    Outline found = backdrop_outline(work, backdrop, effective);
    if (f == 1) read_within_the_edge(found);
    r.outline = outline_on_frame(found, bgr, f, effective);
    r.backdrop_light = backdrop.brightness;
  } else {
    r.outline = find_outline(bgr, effective);
  }
  clock.lap("contour");
  if (r.outline.components.empty()) {
    if (!mask.empty()) throw Error(ErrorKind::no_object, "no object found: the mask is empty");
    // A black frame is the operator's to fix (a lens cap, the lamp off, the exposure), not a
    // missing object: say so.
    const cv::Scalar channel_means = cv::mean(bgr);
    const double level = (channel_means[0] + channel_means[1] + channel_means[2]) / 3;
    if (level < black_frame_level) {
      throw Error(ErrorKind::no_object, "no object found: the frame is black (mean level " +
                                            std::to_string(static_cast<int>(level)) + " of 255)");
    }
    throw Error(ErrorKind::no_object, "no object found: the image has no closed outline");
  }
  // The stages' grids count work pixels: their cost is the work frame's, not the frame's.
  const Params grids = on_work_grid(effective, f);
  const VertexSet vertices = generate_vertices(r.outline, grids);
  clock.lap("vertices");
  r.mesh = triangulate(vertices);
  clock.lap("mesh");
  if (r.mesh.faces.empty()) {
    throw Error(ErrorKind::no_object, "no object found: the outline encloses no triangle");
  }
  if (r.outline.components.size() < static_cast<std::size_t>(effective.max_objects) &&
      effective.max_objects > 1) {
    r.warnings.push_back("found " + std::to_string(r.outline.components.size()) +
                         " objects, max_objects is " + std::to_string(effective.max_objects));
  }

  for (const Stage& stage : mode.stages) {
    stage.run(bgr, grids, r);
    clock.lap(stage.name);
  }
  return r;
}

}  // namespace shadescan
