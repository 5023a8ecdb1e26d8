// `shadescan grab`: one frame from the configured source (or a V4L2 device), as a PNG: the
// reference frame of the empty backdrop (pipeline.background), or a look at focus and exposure.
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "base/error.hpp"
#include "capture/camera/camera_sources.hpp"
#include "capture/replay_source.hpp"
#include "commands.hpp"
#include "config/config.hpp"
#include "io/png_file.hpp"

namespace shadescan::cli {
namespace {

struct GrabArgs {
  std::string config;
  std::string device;
  std::string output;
  int skip = -1;  // -1: 10 for a camera (auto exposure settling), 0 for a replay
  int timeout_ms = 5000;
};

std::unique_ptr<Source> open_source(const GrabArgs& args, bool& camera) {
  if (!args.device.empty()) {
    V4l2Options v4l2;
    v4l2.device = args.device;
    camera = true;
    return make_v4l2_source(v4l2);
  }
  // Without pipeline.background: grab is how a missing or stale one is made anew.
  const Config config = load_config(args.config.empty() ? default_config_path : args.config, false);
  const SourceConfig& s = config.source;
  camera = s.kind == SourceKind::v4l2 || s.kind == SourceKind::libcamera;
  switch (s.kind) {
    case SourceKind::v4l2:
      return make_v4l2_source(s.v4l2);
    case SourceKind::libcamera:
      return make_libcamera_source(s.libcamera);
    case SourceKind::replay:
      return make_replay_source({.path = s.path,
                                 .fps = 0,
                                 .loop = 1,
                                 .live = false,
                                 .max_pixels = config.pipeline.max_pixels});
    case SourceKind::watch:
      break;
  }
  throw Error(ErrorKind::usage,
              "grab: source.kind \"watch\" has no camera to grab from (use --device, or a "
              "configuration whose source is v4l2, libcamera or replay)");
}

void run(const GrabArgs& args) {
  if (!args.config.empty() && !args.device.empty())
    throw Error(ErrorKind::usage, "grab: --config and --device exclude each other");
  if (args.output.empty()) throw Error(ErrorKind::usage, "grab: -o FRAME.png is required");
  if (std::filesystem::path(args.output).extension() != ".png")
    throw Error(ErrorKind::usage, "grab: the output must be a .png, got " + args.output);
  bool camera = false;
  const std::unique_ptr<Source> source = open_source(args, camera);
  // A camera's first frames come before its auto exposure and white balance settle.
  int skip = args.skip >= 0 ? args.skip : camera ? 10 : 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(args.timeout_ms);
  std::string last_problem;
  while (std::chrono::steady_clock::now() < deadline) {
    std::optional<Frame> frame = source->next(std::chrono::milliseconds(100));
    if (!frame) {
      if (source->status().state == SourceState::finished) break;
      continue;
    }
    if (frame->failure) {  // a damaged frame: the next may be whole
      last_problem = frame->failure->what();
      continue;
    }
    if (skip-- > 0) continue;
    write_png(args.output, frame->bgr);
    std::cout << args.output << ": " << frame->bgr.cols << 'x' << frame->bgr.rows << " from "
              << frame->origin << '\n';
    return;
  }
  const SourceStatus status = source->status();
  std::string why = "no frame within " + std::to_string(args.timeout_ms) + " ms (source " +
                    to_string(status.state) + ")";
  if (!status.last_error.empty()) why += ": " + status.last_error;
  if (!last_problem.empty()) why += "; last damaged frame: " + last_problem;
  throw Error(ErrorKind::device, "grab: " + why);
}

}  // namespace

void add_grab_command(CLI::App& app) {
  auto args = std::make_shared<GrabArgs>();
  auto* cmd = app.add_subcommand(
      "grab", "save one frame of the configured source (or a V4L2 device) as a PNG");
  cmd->add_option("--config", args->config,
                  std::string("the daemon's configuration (default ") + default_config_path + ")");
  cmd->add_option("--device", args->device, "a V4L2 device instead, e.g. /dev/video0 (640x480)");
  cmd->add_option("-o,--output", args->output, "the frame, a .png")->required();
  cmd->add_option("--skip", args->skip,
                  "frames skipped first (default 10 from a camera, for its exposure to settle)");
  cmd->add_option("--timeout-ms", args->timeout_ms, "give up after this long without a frame")
      ->capture_default_str()
      ->check(CLI::Range(1, 600000));
  cmd->footer(
      "For pipeline.background: grab the empty backdrop, lit as when scanning, then set\n"
      "background = \"FRAME.png\". Exit 2: usage or configuration; 5: the PNG could not be\n"
      "written; 6: no frame came (no device, unplugged, or the replay is empty).");
  cmd->callback([args] { run(*args); });
}

}  // namespace shadescan::cli
