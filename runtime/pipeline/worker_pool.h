// Threads started once and reused by every draw, so that a frame pays for
// no thread creation. The calling thread takes part as worker 0.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace glint {

class WorkerPool {
 public:
  // A pool of `threads` workers in all (at least 1), the caller included.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  size_t size() const { return threads_.size() + 1; }

  // Calls task(w) once for every w in [0, count) (count must not exceed
  // size()) and returns when all have returned. The caller runs task(0)
  // and then any w no worker has taken yet, so a worker that wakes late
  // (on a virtual machine, a core the host let go idle) costs nothing.
  // The first exception a task throws is rethrown here, after the others end.
  template <class Task>
  void run(size_t count, Task& task) {
    run_erased(count, &task, [](void* context, size_t worker) { (*static_cast<Task*>(context))(worker); });
  }

 private:
  using Trampoline = void (*)(void* context, size_t worker);
  void run_erased(size_t count, void* context, Trampoline trampoline);
  void work();
  void call(size_t task);
  // Takes the next task of run `generation` of `count` tasks; false when none is left.
  bool take(uint64_t generation, size_t count, size_t& task);
  // A taken task is done; the last one of a run wakes the caller.
  void finish(size_t count);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable started_, finished_;
  // Each run() publishes (generation << 16 | task count) in one store, so a
  // worker left behind by an earlier run never pairs one run's generation
  // with another's count. A worker runs once per generation.
  std::atomic<uint64_t> published_{0};
  // The run's (generation << 32 | next task << 16 | tasks taken and not
  // done), so that taking a task and counting it running are one step.
  std::atomic<uint64_t> tasks_{0};
  bool stopping_ = false;
  bool spin_ = true;  // whether waiting threads spin before sleeping: not when there are more workers than cores
  void* context_ = nullptr;
  Trampoline trampoline_ = nullptr;
  std::vector<std::exception_ptr> failures_;
};

}  // namespace glint
