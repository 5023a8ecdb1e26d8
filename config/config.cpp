// Every key is read through one table of known names, so that a typo is an error naming the key
// instead of a silently ignored line: a kiosk daemon is configured once and then forgotten.
#include "config/config.hpp"
#include "base/text.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "base/error.hpp"
#include "base/files.hpp"
#include "io/image_decode.hpp"
#include "io/model_files.hpp"
#include "pipeline/modes.hpp"

namespace shadescan {
namespace {

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& key,
                         const std::string& why) const {
    std::string where = origin_;
    if (node && node->source().begin.line > 0)
      where += ":" + std::to_string(node->source().begin.line);
    throw Error(ErrorKind::config, where + ": " + key + ": " + why);
  }

  // Rejects every key of `table` not in `known`.
  void only(const toml::table& table, const std::string& prefix,
            std::initializer_list<std::string_view> known) const {
    for (const auto& [key, node] : table) {
      if (std::find(known.begin(), known.end(), key.str()) == known.end())
        fail(&node, prefix + std::string(key.str()), "unknown key");
    }
  }

  std::string text(const toml::table& t, const std::string& prefix, std::string_view key,
                   std::string fallback) const {
    const toml::node* node = t.get(key);
    if (!node) return fallback;
    if (const auto* s = node->as_string()) return s->get();
    fail(node, prefix + std::string(key), "must be a string");
  }

  double number(const toml::table& t, const std::string& prefix, std::string_view key,
                double fallback, double min) const {
    const toml::node* node = t.get(key);
    if (!node) return fallback;
    double v = 0;
    if (const auto* i = node->as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = node->as_floating_point()) {
      v = f->get();
    } else {
      fail(node, prefix + std::string(key), "must be a number");
    }
    if (!std::isfinite(v) || v < min)
      fail(node, prefix + std::string(key), "must be a number >= " + format(min));
    return v;
  }

  int integer(const toml::table& t, const std::string& prefix, std::string_view key, int fallback,
              int min, int max = std::numeric_limits<int>::max()) const {
    const toml::node* node = t.get(key);
    if (!node) return fallback;
    const auto* i = node->as_integer();
    if (!i) fail(node, prefix + std::string(key), "must be an integer");
    if (i->get() < min || i->get() > max)
      fail(node, prefix + std::string(key),
           "must be an integer from " + std::to_string(min) + " to " + std::to_string(max));
    return static_cast<int>(i->get());
  }

  bool boolean(const toml::table& t, const std::string& prefix, std::string_view key,
               bool fallback) const {
    const toml::node* node = t.get(key);
    if (!node) return fallback;
    if (const auto* b = node->as_boolean()) return b->get();
    fail(node, prefix + std::string(key), "must be true or false");
  }

  std::string choice(const toml::table& t, const std::string& prefix, std::string_view key,
                     std::string fallback, std::initializer_list<std::string_view> allowed) const {
    std::string v = text(t, prefix, key, std::move(fallback));
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string list;
      for (std::string_view a : allowed)
        list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
      fail(t.get(key), prefix + std::string(key),
           "must be one of " + list + " (got \"" + v + "\")");
    }
    return v;
  }

  const toml::table* table(const toml::table& root, std::string_view key) const {
    const toml::node* node = root.get(key);
    if (!node) return nullptr;
    if (const auto* t = node->as_table()) return t;
    fail(node, std::string(key), "must be a table ([" + std::string(key) + "])");
  }

  static std::string format(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
  }

 private:
  std::string origin_;
};

SourceKind parse_kind(const std::string& kind) {
  if (kind == "replay") return SourceKind::replay;
  if (kind == "v4l2") return SourceKind::v4l2;
  if (kind == "libcamera") return SourceKind::libcamera;
  return SourceKind::watch;
}

void read_source(const Reader& r, const toml::table& t, SourceConfig& s) {
  const std::string p = "source.";
  // Keys of every kind are accepted whatever the kind, so that one documented file lists them all.
  r.only(t, p,
         {"kind", "max_fps", "path", "fps", "loop", "live", "inbox", "after", "attempts", "device",
          "format", "width", "height", "buffers", "timeout_ms", "camera"});
  s.kind = parse_kind(r.choice(t, p, "kind", "watch", {"replay", "watch", "v4l2", "libcamera"}));
  s.max_fps = r.number(t, p, "max_fps", s.max_fps, 0);
  s.path = r.text(t, p, "path", "");
  s.fps = r.number(t, p, "fps", s.fps, 0);
  // A frame period has to fit the clocks' nanosecond counts: one frame in 11 days at the least.
  for (const auto& [key, value] : {std::pair{"max_fps", s.max_fps}, std::pair{"fps", s.fps}}) {
    if (value > 0 && value < 1e-6)
      r.fail(t.get(key), p + key, "must be 0 or at least 0.000001 (one frame in 11 days)");
  }
  s.loop = r.integer(t, p, "loop", s.loop, 0);
  s.live = r.boolean(t, p, "live", s.live);
  s.inbox = r.text(t, p, "inbox", "");
  s.keep_inputs = r.choice(t, p, "after", "delete", {"delete", "keep"}) == "keep";
  s.attempts = r.integer(t, p, "attempts", s.attempts, 1, 1000);

  V4l2Options& v = s.v4l2;
  v.device = r.text(t, p, "device", v.device);
  v.format = r.choice(t, p, "format", v.format, {"auto", "yuyv", "mjpeg", "grey"});
  v.width = r.integer(t, p, "width", v.width, 1, 16384);
  v.height = r.integer(t, p, "height", v.height, 1, 16384);
  v.buffers = r.integer(t, p, "buffers", v.buffers, 1, 32);
  v.timeout_ms = r.integer(t, p, "timeout_ms", v.timeout_ms, 1, 600'000);
  s.libcamera.camera = r.text(t, p, "camera", s.libcamera.camera);
  s.libcamera.width = v.width;
  s.libcamera.height = v.height;

  if (s.kind == SourceKind::replay && s.path.empty())
    r.fail(&t, p + "path", "required for kind = \"replay\" (a directory of images or a video)");
  if (s.kind == SourceKind::v4l2) {
    const toml::node* fps = t.get("fps");
    if (fps && !fps->is_integer()) r.fail(fps, p + "fps", "must be an integer for kind = \"v4l2\"");
    v.fps = r.integer(t, p, "fps", v.fps, 1, 1000);
  }
}

// The [pipeline] table goes through the pipeline's own set_param, so that the daemon and the
// CLI's --set accept exactly the same keys and values.
void read_pipeline(const Reader& r, const toml::table& t, Params& params, int& workers) {
  const auto& keys = param_keys();
  for (const auto& [key, node] : t) {
    const std::string name = "pipeline." + std::string(key.str());
    if (key.str() == "workers") {
      workers = r.integer(t, "pipeline.", "workers", workers, 0, 64);
      continue;
    }
    // A copy of the key, not the binding: clang 14 cannot capture structured bindings.
    if (std::none_of(keys.begin(), keys.end(),
                     [k = key.str()](const ParamInfo& info) { return info.key == k; }))
      r.fail(&node, name, "unknown key");
    std::string value;
    if (const auto* s = node.as_string()) {
      value = s->get();
    } else if (const auto* i = node.as_integer()) {
      value = std::to_string(i->get());
    } else if (const auto* f = node.as_floating_point()) {
      value = Reader::format(f->get());
    } else if (const auto* b = node.as_boolean()) {
      value = b->get() ? "true" : "false";
    } else {
      r.fail(&node, name, "must be a string, number or boolean");
    }
    try {
      set_param(params, key.str(), value);
    } catch (const Error& e) {
      r.fail(&node, name, e.what());
    }
  }
  // Mode names live with the modes, not in set_param: ask them, so a typo fails at start.
  try {
    find_mode(params.mode);
  } catch (const Error& e) {
    r.fail(t.get("mode"), "pipeline.mode", e.what());
  }
}

// pipeline.background is read at start, so that a missing, damaged or mis-sized picture of the
// backdrop stops the daemon with the file and key, not every frame later. A relative path is
// taken from the configuration file's folder.
void read_background(const Reader& r, const toml::node* node, std::string_view origin,
                     Config& config) {
  std::filesystem::path path = config.pipeline.background;
  if (path.is_relative()) path = std::filesystem::path(origin).parent_path() / path;
  try {
    config.background = load_image(path, config.pipeline.max_pixels);
  } catch (const Error& e) {
    r.fail(node, "pipeline.background", e.what());
  }
  int width = 0, height = 0;
  if (config.source.kind == SourceKind::v4l2) {
    width = config.source.v4l2.width;
    height = config.source.v4l2.height;
  } else if (config.source.kind == SourceKind::libcamera) {
    width = config.source.libcamera.width;
    height = config.source.libcamera.height;
  }
  if (width > 0 && (config.background.cols != width || config.background.rows != height))
    r.fail(node, "pipeline.background",
           path.string() + " is " + std::to_string(config.background.cols) + "x" +
               std::to_string(config.background.rows) + ", the camera's frames " +
               std::to_string(width) + "x" + std::to_string(height));
}

// output.preview_size: "WIDTHxHEIGHT", each side from 16 (the renderer's least) to 8192.
cv::Size read_preview_size(const Reader& r, const toml::table& t, cv::Size fallback) {
  const toml::node* node = t.get("preview_size");
  if (!node) return fallback;
  const auto* s = node->as_string();
  const auto size = s ? parse_size(s->get()) : std::nullopt;
  if (!size || size->first < 16 || size->second < 16 || size->first > 8192 || size->second > 8192)
    r.fail(node, "output.preview_size",
           "must be a string \"WIDTHxHEIGHT\", each side 16 to 8192 (e.g. \"480x360\")");
  return {size->first, size->second};
}

void read_output(const Reader& r, const toml::table& t, OutputConfig& o) {
  const std::string p = "output.";
  r.only(t, p, {"spool", "formats", "keep", "metrics", "preview_size"});
  o.spool = r.text(t, p, "spool", o.spool.string());
  if (o.spool.empty()) r.fail(t.get("spool"), p + "spool", "must not be empty");
  o.metrics = r.text(t, p, "metrics", "");
  if (const toml::node* node = t.get("metrics")) {
    if (o.metrics.empty()) r.fail(node, p + "metrics", "must not be empty");
    if (!o.metrics.has_filename())
      r.fail(node, p + "metrics",
             "must name a file, not a directory (\"" + o.metrics.string() + "\")");
  }
  o.keep = r.integer(t, p, "keep", o.keep, 0);
  if (const toml::node* node = t.get("formats")) {
    const auto* list = node->as_array();
    if (!list || list->empty()) r.fail(node, p + "formats", "must be a non-empty array of names");
    o.formats.clear();
    std::vector<std::string> known = model_formats();
    known.emplace_back(preview_format);
    for (const toml::node& item : *list) {
      const auto* s = item.as_string();
      if (!s || std::find(known.begin(), known.end(), s->get()) == known.end())
        r.fail(&item, p + "formats", "each must be one of " + join(known));
      if (std::find(o.formats.begin(), o.formats.end(), s->get()) != o.formats.end())
        r.fail(&item, p + "formats", "\"" + s->get() + "\" is listed twice");
      o.formats.push_back(s->get());
      // Both would be <id>.png: the obj's texture is the frame, the preview a picture of the model.
      if (std::find(o.formats.begin(), o.formats.end(), "obj") != o.formats.end() &&
          std::find(o.formats.begin(), o.formats.end(), preview_format) != o.formats.end())
        r.fail(&item, p + "formats",
               "\"obj\" and \"png\" cannot be listed together: both write <id>.png (the "
               "obj's texture, the preview)");
    }
  }
  o.preview_size = read_preview_size(r, t, o.preview_size);
}

// The same directory, judged on the names alone (the spool may not exist yet).
bool same_directory(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto normal = [](const std::filesystem::path& p) {
    std::error_code ec;
    std::filesystem::path n = std::filesystem::absolute(p, ec).lexically_normal();
    return n.has_filename() ? n : n.parent_path();  // "/var/spool/x/" is "/var/spool/x"
  };
  return normal(a) == normal(b);
}

// output.metrics is probed at start as pipeline.background is read: an unwritable path stops the
// daemon naming the key, where a failed write would only be logged while the daemon runs on
// without metrics. Only when the key is set: the default lies in the spool, which the daemon
// creates and checks itself at start, as it does a spool still to be created that the key names.
void check_metrics(const Reader& r, const toml::node* node, const Config& config) {
  const std::filesystem::path& path = config.output.metrics;
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec) && same_directory(folder, config.output.spool)) return;
  try {
    check_writable(path);
  } catch (const Error& e) {
    r.fail(node, "output.metrics", e.what());
  }
}

}  // namespace

const char* to_string(SourceKind kind) noexcept {
  switch (kind) {
    case SourceKind::replay:
      return "replay";
    case SourceKind::watch:
      return "watch";
    case SourceKind::v4l2:
      return "v4l2";
    case SourceKind::libcamera:
      return "libcamera";
  }
  return "unknown";
}

Config parse_config(std::string_view text, std::string_view origin, bool daemon_files) {
  const Reader r{std::string(origin)};
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw Error(ErrorKind::config, std::string(origin) + ":" +
                                       std::to_string(e.source().begin.line) + ": " +
                                       std::string(e.description()));
  }
  for (const auto& [key, node] : root) {
    if (key != "source" && key != "pipeline" && key != "output")
      r.fail(&node, std::string(key.str()),
             "unknown table (known: [source], [pipeline], [output])");
  }
  Config config;
  if (const toml::table* t = r.table(root, "source")) read_source(r, *t, config.source);
  if (const toml::table* t = r.table(root, "pipeline"))
    read_pipeline(r, *t, config.pipeline, config.workers);
  if (const toml::table* t = r.table(root, "output")) read_output(r, *t, config.output);
  if (daemon_files && !config.pipeline.background.empty()) {
    const toml::table* t = r.table(root, "pipeline");
    read_background(r, t ? t->get("background") : nullptr, origin, config);
  }
  if (daemon_files && !config.output.metrics.empty())
    check_metrics(r, root["output"]["metrics"].node(), config);
  return config;
}

Config load_config(const std::filesystem::path& file, bool daemon_files) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(ErrorKind::config,
                file.string() + ": cannot read the configuration file: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), file.string(), daemon_files);
}

std::filesystem::path inbox_path(const Config& config) {
  return config.source.inbox.empty() ? config.output.spool / "inbox" : config.source.inbox;
}

std::filesystem::path metrics_path(const Config& config) {
  return config.output.metrics.empty() ? config.output.spool / "metrics.prom"
                                       : config.output.metrics;
}

}  // namespace shadescan

namespace shadescan {

bool same_source(const SourceConfig& a, const SourceConfig& b) {
  const V4l2Options &v = a.v4l2, &w = b.v4l2;
  const LibcameraOptions &l = a.libcamera, &m = b.libcamera;
  // max_fps is applied by the loop, not the source: changing it needs no reopen.
  return a.kind == b.kind && a.path == b.path && a.fps == b.fps && a.loop == b.loop &&
         a.live == b.live && a.inbox == b.inbox && a.keep_inputs == b.keep_inputs &&
         a.attempts == b.attempts && v.device == w.device && v.format == w.format &&
         v.width == w.width && v.height == w.height && v.fps == w.fps && v.buffers == w.buffers &&
         v.timeout_ms == w.timeout_ms && l.camera == m.camera && l.width == m.width &&
         l.height == m.height;
}

}  // namespace shadescan
