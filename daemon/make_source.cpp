#include "daemon/make_source.hpp"

#include "base/error.hpp"
#include "capture/replay_source.hpp"
#include "capture/watch_source.hpp"
#ifdef SHADESCAN_HAVE_CAMERA
#include "capture/camera/camera_sources.hpp"
#endif

namespace shadescan {

std::unique_ptr<Source> make_source(const Config& config, const Spool& spool) {
  const SourceConfig& s = config.source;
  switch (s.kind) {
    case SourceKind::replay:
      return make_replay_source({.path = s.path,
                                 .fps = s.fps,
                                 .loop = s.loop,
                                 .live = s.live,
                                 .max_pixels = config.pipeline.max_pixels});
    case SourceKind::watch:
      return make_watch_source({.inbox = inbox_path(config),
                                .processing = spool.processing(),
                                .done = spool.done(),
                                .failed = spool.failed(),
                                .keep = s.keep_inputs,
                                .attempts = s.attempts,
                                .max_pixels = config.pipeline.max_pixels});
    case SourceKind::v4l2:
    case SourceKind::libcamera:
#ifdef SHADESCAN_HAVE_CAMERA
      if (s.kind == SourceKind::v4l2) return make_v4l2_source(s.v4l2);
      return make_libcamera_source(s.libcamera);
#else
      throw Error(ErrorKind::config, std::string("source.kind: \"") + to_string(s.kind) +
                                         "\" is not available: this shadescand was built "
                                         "without capture/camera");
#endif
  }
  throw Error(ErrorKind::config, "source.kind: unknown");
}

}  // namespace shadescan
