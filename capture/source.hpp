#pragma once
// One small interface for every frame source (replay, watch folder, V4L2, libcamera).

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "frame.hpp"

namespace shadescan {

enum class SourceState {
  opening,       // not yet delivering
  streaming,     // frames flow
  waiting,       // no device yet (e.g. "waiting for camera"); keeps trying
  disconnected,  // lost the device; reopening with back-off
  finished,      // a replay that ended; next() returns nothing from now on
};

const char* to_string(SourceState state) noexcept;

struct SourceStatus {
  SourceState state = SourceState::opening;
  std::string last_error;        // empty when none
  std::uint64_t reconnects = 0;  // successful reopen after a loss
  std::uint64_t dropped = 0;     // frames the source itself skipped or refused (stale, corrupt)
};

// What became of a frame, told back to its source so that file-backed inputs can be retired.
enum class FrameOutcome {
  published,  // model files and record are in out/
  failed,     // the failure record is written; the input belongs in quarantine
  released,   // never processed (the daemon is stopping): keep the input for the next run
};

class Source {
 public:
  virtual ~Source() = default;
  // Waits at most `timeout` for the next frame; nullopt when none came in time or the source has
  // finished (status().state tells which). Never blocks longer, so the daemon stays responsive.
  virtual std::optional<Frame> next(std::chrono::milliseconds timeout) = 0;
  virtual SourceStatus status() const = 0;

  // Called from the daemon's pipeline thread just before the pipeline runs on the frame, so that
  // a file-backed source can count the runs that died while working on an input.
  virtual void begin_processing(const Frame& /*frame*/) {}
  // Called once per frame handed out, from the daemon's pipeline thread (which is not the thread
  // calling next()). Live sources have nothing to retire.
  virtual void acknowledge(const Frame& /*frame*/, FrameOutcome /*outcome*/) {}
  // A live source outruns the pipeline and loses frames (the newest wins); a file-backed source
  // is throttled instead, so that every input is processed.
  virtual bool live() const { return true; }
};

}  // namespace shadescan
