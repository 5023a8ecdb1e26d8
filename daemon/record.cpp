#include "record.hpp"

#include "frame_id.hpp"

namespace shadescan {

nlohmann::json frame_record(const Frame& frame, const std::string& id, const Params& params) {
  return {
      {"id", id},
      {"input", frame.origin},
      {"frame", frame.sequence},
      {"captured_at", rfc3339(frame.captured_at)},
      {"mode", params.mode},
      {"params_hash", params_hash(params)},
      {"vertices", 0},
      {"faces", 0},
      {"delta", 0.0},
      {"timings_ms", nlohmann::json::object()},
      {"warnings", nlohmann::json::array()},
      {"ok", false},
      {"error", nullptr},
  };
}

void record_reconstruction(nlohmann::json& record, const Reconstruction& r) {
  record["vertices"] = r.mesh.points.size();
  record["faces"] = r.mesh.faces.size();
  record["delta"] = r.delta;
  nlohmann::json timings = nlohmann::json::object();
  for (const StageTiming& t : r.timings) timings[t.stage] = t.ms;
  record["timings_ms"] = std::move(timings);
  record["warnings"] = r.warnings;
  record["ok"] = true;
  record["error"] = nullptr;
}

void record_failure(nlohmann::json& record, const std::string& kind, const std::string& message) {
  record["ok"] = false;
  record["error"] = message;
  record["error_kind"] = kind;
}

}  // namespace shadescan
