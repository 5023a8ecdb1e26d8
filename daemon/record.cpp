#include "daemon/record.hpp"

#include "daemon/frame_id.hpp"

namespace shadescan {

nlohmann::json record_json(const FrameResult& r) {
  nlohmann::json timings = nlohmann::json::object();
  for (const StageTiming& t : r.timings) timings[t.stage] = t.ms;
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectSummary& o : r.objects)
    objects.push_back(
        {{"area_px", o.area}, {"bbox", {o.bounds.x, o.bounds.y, o.bounds.width, o.bounds.height}}});
  nlohmann::json record = {
      {"id", r.id},
      {"input", r.input},
      {"frame", r.frame},
      {"captured_at", rfc3339(r.captured_at)},
      {"mode", r.mode},
      {"params_hash", r.params_hash},
      {"vertices", r.vertices},
      {"faces", r.faces},
      {"delta", r.delta},
      {"objects", std::move(objects)},
      {"timings_ms", std::move(timings)},
      {"warnings", r.warnings},
      {"ok", r.ok()},
      {"error", nullptr},
  };
  if (r.ok()) record["work_factor"] = r.work_factor;
  if (r.light) {
    record["light"] = {(*r.light)[0], (*r.light)[1], (*r.light)[2]};
    record["light_ambient"] = r.ambient;
  }
  if (r.error_kind) {
    record["error"] = r.error;
    record["error_kind"] = to_string(*r.error_kind);
  }
  return record;
}

}  // namespace shadescan
