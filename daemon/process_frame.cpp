#include "process_frame.hpp"

#include <chrono>

#include "record.hpp"

namespace shadescan {

FrameResult process_frame(const Frame& frame, const Params& params, const std::string& id) {
  FrameResult result;
  result.record = frame_record(frame, id, params);
  if (frame.failure) {
    record_failure(result.record, to_string(frame.failure->kind()), frame.failure->what());
    return result;
  }
  try {
    const Reconstruction r = reconstruct(frame.bgr, params);
    const auto start = std::chrono::steady_clock::now();
    auto model = std::make_unique<Model>(build_model(r));
    record_reconstruction(result.record, r);
    result.record["timings_ms"]["build_model"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    result.model = std::move(model);
  } catch (const Error& e) {
    record_failure(result.record, to_string(e.kind()), e.what());
  } catch (const std::exception& e) {
    // Not an Error: a defect in the pipeline, still an outcome of this frame alone.
    record_failure(result.record, "internal", e.what());
  }
  return result;
}

}  // namespace shadescan
