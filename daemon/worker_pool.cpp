#include "daemon/worker_pool.hpp"

#include <sched.h>

#include <algorithm>
#include <opencv2/core/utility.hpp>

namespace shadescan {

// Owned jointly by the pool and its threads, so that an abandoned thread still finds it.
struct WorkerPool::Shared {
  std::mutex mutex;
  std::condition_variable work_ready;
  std::condition_variable work_done;
  std::deque<Job> queue;
  std::deque<Finished> done;
  int in_flight = 0;
  bool stopping = false;
};

void WorkerPool::work(const std::shared_ptr<Shared>& shared) {
  // The workers are the parallelism: OpenCV's own threads on top would only contend with them.
  cv::setNumThreads(1);
  for (;;) {
    Job job;
    {
      std::unique_lock lock(shared->mutex);
      shared->work_ready.wait(lock, [&] { return shared->stopping || !shared->queue.empty(); });
      if (shared->queue.empty()) return;  // stopping
      job = std::move(shared->queue.front());
      shared->queue.pop_front();
    }
    Finished finished;
    finished.order = job.order;
    decode_frame(job.frame);
    finished.result = process_frame(job.frame, job.params, job.id, job.background);
    if (job.spool) {
      try {
        finished.staged =
            stage_frame(*job.spool, finished.result, job.formats, job.frame.bgr, job.preview_size);
      } catch (const std::exception&) {
        // A full disk, say: the daemon's thread stages it again, and reports the error then.
      }
    }
    finished.frame = std::move(job.frame);
    {
      const std::lock_guard lock(shared->mutex);
      shared->done.push_back(std::move(finished));
    }
    shared->work_done.notify_all();
  }
}

WorkerPool::WorkerPool(int workers) : shared_(std::make_shared<Shared>()) {
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back(work, shared_);
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(shared_->mutex);
    shared_->stopping = true;
    shared_->queue.clear();
  }
  shared_->work_ready.notify_all();
  for (std::thread& t : threads_) {
    if (abandoned_) {
      t.detach();
    } else {
      t.join();
    }
  }
}

int WorkerPool::in_flight() const {
  const std::lock_guard lock(shared_->mutex);
  return shared_->in_flight;
}

void WorkerPool::submit(Job job) {
  {
    const std::lock_guard lock(shared_->mutex);
    shared_->queue.push_back(std::move(job));
    ++shared_->in_flight;
  }
  shared_->work_ready.notify_one();
}

std::optional<Finished> WorkerPool::next_finished(std::chrono::milliseconds timeout) {
  std::unique_lock lock(shared_->mutex);
  if (!shared_->work_done.wait_for(lock, timeout, [&] { return !shared_->done.empty(); }))
    return std::nullopt;
  Finished f = std::move(shared_->done.front());
  shared_->done.pop_front();
  --shared_->in_flight;
  return f;
}

void WorkerPool::abandon() { abandoned_ = true; }

int default_workers() {
  // The cores this process may run on (taskset, cgroup cpusets), not all the machine has.
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::clamp(CPU_COUNT(&set), 1, 64);
  return std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 64);
}

}  // namespace shadescan
