#include "daemon/frame_result.hpp"

#include <exception>

namespace shadescan {

FrameResult process_frame(const Frame& frame, const Params& params, const std::string& id,
                          const cv::Mat& background) {
  FrameResult result;
  result.id = id;
  result.input = frame.origin;
  result.frame = frame.sequence;
  result.captured_at = frame.captured_at;
  result.mode = params.mode;
  result.params_hash = params_hash(params);
  const auto fail = [&](ErrorKind kind, const std::string& message) {
    result.error_kind = kind;
    result.error = message;
  };
  if (frame.failure) {
    fail(frame.failure->kind(), frame.failure->what());
    return result;
  }
  try {
    const Reconstruction r = reconstruct(frame.bgr, params, {}, background);
    const auto start = std::chrono::steady_clock::now();
    auto model = std::make_unique<Model>(build_model(r, params));
    result.vertices = model->n_vertices();
    result.faces = model->n_faces();
    result.delta = r.delta;
    result.timings = r.timings;
    result.timings.push_back({"build_model", std::chrono::duration<double, std::milli>(
                                                 std::chrono::steady_clock::now() - start)
                                                 .count()});
    result.warnings = r.warnings;
    result.objects = summarise_objects(r.outline);
    result.light = r.light;
    result.ambient = r.ambient;
    result.work_factor = r.work_factor;
    result.model = std::move(model);
  } catch (const Error& e) {
    fail(e.kind(), e.what());
  } catch (const std::exception& e) {
    // Not an Error: a defect in the pipeline, still an outcome of this frame alone.
    fail(ErrorKind::internal, e.what());
  }
  return result;
}

}  // namespace shadescan
