#include "footing/platform/worker_pool.hpp"

namespace footing::platform {

WorkerPool::WorkerPool(int threads) {
  const int extra = threads > 1 ? threads - 1 : 0;
  workers_.reserve(static_cast<std::size_t>(extra));
  try {
    for (int i = 0; i < extra; ++i) workers_.emplace_back([this] { work(); });
  } catch (...) {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
    throw;
  }
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

// Tasks are taken one index at a time, so a fast thread takes more of them; which thread
// runs which task does not matter to the results (ParallelRunner's contract). Returns how
// many this thread ran.
int WorkerPool::take_tasks(const TaskRef& task, int count) noexcept {
  int ran = 0;
  for (int i = next_.fetch_add(1, std::memory_order_relaxed); i < count;
       i = next_.fetch_add(1, std::memory_order_relaxed)) {
    task(i);
    ++ran;
  }
  return ran;
}

void WorkerPool::run(int count, TaskRef task) noexcept {
  if (count <= 0) return;
  if (workers_.empty() || count == 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  {
    const std::lock_guard lock(mutex_);
    task_ = &task;
    count_ = count;
    finished_ = 0;
    next_.store(0, std::memory_order_relaxed);
    ++generation_;
  }
  wake_.notify_all();
  const int ran = take_tasks(task, count);
  std::unique_lock lock(mutex_);
  finished_ += ran;
  // Also wait for every worker that took this generation to leave take_tasks: one that
  // is late must not reach the next run()'s indices with this run's task.
  done_.wait(lock, [&] { return finished_ == count_ && active_ == 0; });
  task_ = nullptr;
}

void WorkerPool::work() noexcept {
  std::uint64_t seen = 0;
  for (;;) {
    const TaskRef* task = nullptr;
    int count = 0;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      task = task_;
      count = count_;
      if (task == nullptr) continue;  // woke after that run() had ended
      ++active_;
    }
    const int ran = take_tasks(*task, count);
    bool done = false;
    {
      const std::lock_guard lock(mutex_);
      finished_ += ran;
      --active_;
      done = finished_ == count_ && active_ == 0;
    }
    if (done) done_.notify_one();
  }
}

}  // namespace footing::platform
