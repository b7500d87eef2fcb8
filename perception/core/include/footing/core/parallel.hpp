// Running independent pieces of one computation on several cores, without perception
// code knowing about threads: an algorithm splits its work into `count` tasks and hands
// them to a ParallelRunner, which the composition root provides (platform's WorkerPool,
// threads created at start-up) or not (SerialRunner: the tasks run one after the other on
// the caller's thread). Results must not depend on which runner runs them.
#pragma once

#include <memory>

namespace footing {

// A non-owning reference to a callable `void(int task) noexcept`, so that handing a lambda
// to a runner allocates nothing (std::function may). The callable must outlive the call.
class TaskRef {
 public:
  template <typename F>
  TaskRef(F& f) noexcept  // NOLINT(google-explicit-constructor): a view, like std::span
      : object_(std::addressof(f)), call_([](void* o, int task) noexcept { (*static_cast<F*>(o))(task); }) {}

  void operator()(int task) const noexcept { call_(object_, task); }

 private:
  void* object_;
  void (*call_)(void*, int) noexcept;
};

class ParallelRunner {
 public:
  virtual ~ParallelRunner() = default;
  // How many tasks can run at once (the calling thread included).
  [[nodiscard]] virtual int concurrency() const noexcept = 0;
  // Runs task(0) .. task(count - 1), each exactly once, and returns when all have
  // returned. Never allocates, never throws.
  virtual void run(int count, TaskRef task) noexcept = 0;
};

class SerialRunner final : public ParallelRunner {
 public:
  [[nodiscard]] int concurrency() const noexcept override { return 1; }
  void run(int count, TaskRef task) noexcept override {
    for (int i = 0; i < count; ++i) task(i);
  }
};

}  // namespace footing
