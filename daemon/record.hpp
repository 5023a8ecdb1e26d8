#pragma once
// The JSON record of one frame, as published in out/<id>.json or failed/<name>.json: the one
// place a FrameResult becomes JSON (README-daemon.md lists the fields).

#include <nlohmann/json.hpp>

#include "daemon/frame_result.hpp"

namespace shadescan {

// id, input, frame, captured_at, mode, params_hash, vertices, faces, delta, timings_ms (per
// stage), warnings, ok, error; error_kind when the frame failed.
nlohmann::json record_json(const FrameResult& result);

}  // namespace shadescan
