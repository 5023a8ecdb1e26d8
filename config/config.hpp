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
// `background` false leaves pipeline.background unread (`shadescan grab`, which makes that picture,
// must work when it is missing or stale).
Config load_config(const std::filesystem::path& file, bool background = true);

// As load_config, on text; `origin` names it in messages.
Config parse_config(std::string_view text, std::string_view origin, bool background = true);

// The watch inbox after defaulting: source.inbox, or <spool>/inbox when it is not set.
std::filesystem::path inbox_path(const Config& config);

// Whether two source tables describe the same source, so that a reload that changes only the
// pipeline or output keeps the source (and its camera) open.
bool same_source(const SourceConfig& a, const SourceConfig& b);

}  // namespace shadescan
