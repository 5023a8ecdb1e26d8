#pragma once
// One small interface for every frame source (replay, watch folder, V4L2, libcamera).

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "capture/frame.hpp"

namespace shadescan {

enum class SourceState {
  opening,       // not yet delivering
  streaming,     // frames flow
  waiting,       // no device yet (e.g. "waiting for camera"); keeps trying
  disconnected,  // lost the device; reopening with back-off
  finished,      // a replay that ended; next() returns nothing from now on
};

const char* to_string(SourceState state) noexcept;

// Frames a source lost, by reason. Sources are the one place drops are counted: a live source
// keeps only the newest frame for the daemon, so a slow pipeline or max_fps shows up here too.
struct DropCounts {
  std::uint64_t superseded = 0;  // a newer frame came before this one was taken (never decoded)
  std::uint64_t damaged = 0;     // refused by the frame checks or did not decode
  std::uint64_t total() const { return superseded + damaged; }
  DropCounts& operator+=(const DropCounts& other) {
    superseded += other.superseded;
    damaged += other.damaged;
    return *this;
  }
};

struct SourceStatus {
  SourceState state = SourceState::opening;
  std::string last_error;        // empty when none
  std::uint64_t captured = 0;    // frames the source produced, those it dropped included
  std::uint64_t reconnects = 0;  // successful reopen after a loss
  DropCounts dropped;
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

  // Called once per frame handed out. Live sources have nothing to retire.
  virtual void acknowledge(const Frame& /*frame*/, FrameOutcome /*outcome*/) {}
  // acknowledge(failed) for a source that quarantines_failures(), with the name the failure
  // record was written under (failed/<as>.json): the input goes to failed/<as>.
  virtual void quarantine(const Frame& frame, const std::string& /*as*/) {
    acknowledge(frame, FrameOutcome::failed);
  }
  // A live source outruns the pipeline and loses frames (the newest wins, in the source's one
  // slot); a file-backed source is only read when the daemon wants a frame, so that every input
  // is processed.
  virtual bool live() const { return true; }
  // From now on, frames of image files come undecoded (Frame::encoded) where the source can:
  // the daemon decodes them on its pipeline workers, in parallel, instead of on its one thread.
  virtual void hand_out_encoded() {}
  // Whether a frame that failed is an input to quarantine (failed/<name> with its record) rather
  // than a record in out/: true for inputs someone handed in, false for captures.
  virtual bool quarantines_failures() const { return false; }
};

}  // namespace shadescan
