#pragma once
// The pipeline's threads. The daemon's own thread never runs the pipeline: it keeps signals,
// status.json and the watchdog alive however long a frame takes, and it alone talks to the
// source and the spool. Frames go in numbered; results come back in any order, and the loop
// publishes them in capture order.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "capture/frame.hpp"
#include "daemon/frame_result.hpp"
#include "daemon/spool.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

struct Job {
  std::uint64_t order = 0;  // capture order, which is publish order
  Frame frame;              // decoded by the worker when it comes encoded
  Params params;       // as configured when the frame was taken: a reload applies to later frames
  cv::Mat background;  // params.background's picture, shared read-only; empty when not set
  std::string id;
  // When set, the worker also stages the result's files for publishing in out/ (the spool
  // outlives every job: a reload that replaces it waits until none is in flight).
  const Spool* spool = nullptr;
  std::vector<std::string> formats;
  cv::Size preview_size;  // output.preview_size, for "png"
};

struct Finished {
  std::uint64_t order = 0;
  Frame frame;
  FrameResult result;
  std::optional<StagedPublish> staged;  // empty: not staged, or staging failed (retried later)
};

class WorkerPool {
 public:
  explicit WorkerPool(int workers);
  // Joins the threads, or, after abandon(), leaves them to the process's exit.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int workers() const { return static_cast<int>(threads_.size()); }
  // Jobs submitted and not yet returned by next_finished.
  int in_flight() const;
  // Room for another job with at most `per_worker` jobs submitted per worker: more than one keeps
  // a worker from waiting while the daemon's thread publishes (fsyncs) the frame before.
  bool has_room(int per_worker) const { return in_flight() < per_worker * workers(); }

  void submit(Job job);
  // A finished job, waiting at most `timeout`.
  std::optional<Finished> next_finished(std::chrono::milliseconds timeout);

  // The jobs still running are given up (a frame cannot be stopped halfway through a stage):
  // their threads are detached and the process must end with std::_Exit, not by unwinding.
  void abandon();

 private:
  struct Shared;
  static void work(const std::shared_ptr<Shared>& shared);
  std::shared_ptr<Shared> shared_;
  std::vector<std::thread> threads_;
  bool abandoned_ = false;
};

// pipeline.workers = 0: one per core.
int default_workers();

}  // namespace shadescan
