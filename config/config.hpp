#pragma once
// The daemon's configuration: one TOML file turned into validated structs.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "capture/camera_options.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

enum class SourceKind { replay, watch, v4l2, libcamera };

const char* to_string(SourceKind kind) noexcept;

struct SourceConfig {
  SourceKind kind = SourceKind::watch;
  double max_fps = 0;  // frames the pipeline takes per second at most; 0 = every frame

  // replay
  std::filesystem::path path;
  double fps = 30;
  int loop = 1;  // 0 = forever
  bool live = false;

  // watch
  std::filesystem::path inbox;  // empty = <spool>/inbox
  bool keep_inputs = false;     // after = "keep"
  int attempts = 5;

  V4l2Options v4l2;            // kind = "v4l2"; fps, width, height shared with the keys above
  LibcameraOptions libcamera;  // kind = "libcamera"
};

// output.formats names the model formats (model_formats(): "om", "ply", "obj", "stl", "glb") and
// this one, which is no model: <id>.png, a picture of the model (the render code's three-quarter
// view, in its colours) for a kiosk screen without a 3D viewer.
inline constexpr std::string_view preview_format = "png";

struct OutputConfig {
  std::filesystem::path spool = "/var/spool/shadescan";
  std::vector<std::string> formats = {"om"};
  int keep = 1000;                  // records kept in out/; 0 = unlimited
  std::filesystem::path metrics;    // output.metrics; empty = <spool>/metrics.prom (metrics_path)
  cv::Size preview_size{480, 360};  // of the "png" preview
};

struct Config {
  SourceConfig source;
  Params pipeline;
  // pipeline.workers: the daemon's pipeline threads, 0 = one per core. In [pipeline] because it
  // is about running the pipeline, but not a Param: it changes no result.
  int workers = 0;
  OutputConfig output;
  // pipeline.background read at start (BGR); empty when the key is not set.
  cv::Mat background;
};

inline constexpr const char* default_config_path = "/etc/shadescan/shadescan.toml";

// Throws Error(config) whose message starts with the file name (and line, when known) and names
// the offending key: "shadescan.toml:4: source.fps: must be a number >= 0".
// The files the daemon needs from its start are tried here, so that a bad one is refused like
// any bad value: pipeline.background is read, and an output.metrics that is set is probed for
// writing (a file created beside it and removed). `daemon_files` false skips both (`shadescan
// grab`, which makes that picture, must work when it is missing or stale, and writes no metrics).
Config load_config(const std::filesystem::path& file, bool daemon_files = true);

// As load_config, on text; `origin` names it in messages.
Config parse_config(std::string_view text, std::string_view origin, bool daemon_files = true);

// The watch inbox after defaulting: source.inbox, or <spool>/inbox when it is not set.
std::filesystem::path inbox_path(const Config& config);

// The Prometheus metrics file after defaulting: output.metrics, or <spool>/metrics.prom.
std::filesystem::path metrics_path(const Config& config);

// Whether two source tables describe the same source, so that a reload that changes only the
// pipeline or output keeps the source (and its camera) open.
bool same_source(const SourceConfig& a, const SourceConfig& b);

}  // namespace shadescan
