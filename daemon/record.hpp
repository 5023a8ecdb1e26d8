#pragma once
// The JSON record of one frame, as published in out/<id>.json or failed/<name>.json.

#include <nlohmann/json.hpp>
#include <string>

#include "capture/frame.hpp"
#include "pipeline/reconstruct.hpp"

namespace shadescan {

// id, input, frame, captured_at, mode, params_hash; the result fields empty, ok = false.
nlohmann::json frame_record(const Frame& frame, const std::string& id, const Params& params);

// vertices, faces, delta, timings_ms (per stage), warnings; ok = true, error = null.
void record_reconstruction(nlohmann::json& record, const Reconstruction& r);

// ok = false, error = message, error_kind = "bad_input" | "no_object" | ...
void record_failure(nlohmann::json& record, const std::string& kind, const std::string& message);

}  // namespace shadescan
