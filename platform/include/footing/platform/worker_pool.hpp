// A ParallelRunner on threads made at start-up: run() hands tasks to `threads - 1` workers
// and to the calling thread, and returns when every task has returned. For the
// Felzenszwalb segmenter's tasks (FelzenszwalbParams::threads and bands; footing-segment
// uses it, footingd not yet): the workers sleep between frames and never allocate after
// construction.
//
// run() waits for the other threads' tasks without a timeout: they are bounded
// computations already running, so the wait ends when the slowest of them ends (a task
// that blocks would hang run(); tasks must not block). Not reentrant: one run() at a time.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "footing/core/parallel.hpp"

namespace footing::platform {

class WorkerPool final : public ParallelRunner {
 public:
  // threads: 1.. (the caller's thread counts; 1 makes no threads). Allocates and starts
  // the workers; std::system_error if a thread cannot be started.
  explicit WorkerPool(int threads);
  ~WorkerPool() override;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  [[nodiscard]] int concurrency() const noexcept override { return static_cast<int>(workers_.size()) + 1; }
  void run(int count, TaskRef task) noexcept override;

 private:
  void work() noexcept;
  int take_tasks(const TaskRef& task, int count) noexcept;

  std::mutex mutex_;
  std::condition_variable wake_;   // workers: a new generation or stop
  std::condition_variable done_;   // run(): the last task has returned
  std::uint64_t generation_ = 0;   // guarded by mutex_
  bool stop_ = false;              // guarded by mutex_
  const TaskRef* task_ = nullptr;  // guarded by mutex_; valid during a generation
  int count_ = 0;                  // guarded by mutex_
  std::atomic<int> next_{0};       // the next task index to take
  int finished_ = 0;               // guarded by mutex_: tasks returned this generation
  int active_ = 0;                 // guarded by mutex_: workers inside take_tasks
  std::vector<std::thread> workers_;
};

}  // namespace footing::platform
