// A fixed pool of workers woken by a generation counter. A draw runs its
// stages back to back, so waiting threads spin a little before they sleep:
// waking a sleeping thread costs far more than a stage's gap, most of all
// on virtual machines. Tasks are taken, not handed out, so the caller
// does the tasks of a worker that has not woken yet instead of waiting.
#include "runtime/pipeline/worker_pool.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace glint {

namespace {

constexpr std::chrono::microseconds kSpinBeforeSleeping{200};

// The low bits of WorkerPool::published_ hold a run's task count.
constexpr int kCountBits = 16;
constexpr uint64_t kCountMask = (uint64_t{1} << kCountBits) - 1;

// Spins until `done()` or kSpinBeforeSleeping passes; true when done.
// With more workers than cores a spinning thread would take the core of
// one with work, so then nobody spins.
template <class Done>
bool spin_until(bool spin, Done done) {
  if (!spin) return done();
  const auto deadline = std::chrono::steady_clock::now() + kSpinBeforeSleeping;
  for (int round = 0;; ++round) {
    if (done()) return true;
    if (round % 64 == 63 && std::chrono::steady_clock::now() > deadline) return false;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

// WorkerPool::tasks_: the run's generation, its next task and its tasks running.
constexpr int kNextShift = 16, kGenerationShift = 32;
constexpr uint64_t kFieldMask = 0xFFFF;

uint64_t generation_of_tasks(uint64_t tasks) { return tasks >> kGenerationShift; }
size_t next_task(uint64_t tasks) { return static_cast<size_t>((tasks >> kNextShift) & kFieldMask); }
size_t tasks_running(uint64_t tasks) { return static_cast<size_t>(tasks & kFieldMask); }

}  // namespace

WorkerPool::WorkerPool(int threads) {
  const size_t count = static_cast<size_t>(std::clamp<int>(threads, 1, static_cast<int>(kCountMask)));
  spin_ = count <= std::max(1u, std::thread::hardware_concurrency());
  failures_.resize(count);
  for (size_t worker = 1; worker < count; ++worker) threads_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  started_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void WorkerPool::call(size_t task) {
  try {
    trampoline_(context_, task);
  } catch (...) {
    failures_[task] = std::current_exception();
  }
}

bool WorkerPool::take(uint64_t generation, size_t count, size_t& task) {
  uint64_t tasks = tasks_.load(std::memory_order_acquire);
  for (;;) {
    // Another run, or this one with every task taken: nothing to do.
    if (generation_of_tasks(tasks) != (generation & 0xFFFFFFFF) || next_task(tasks) >= count) return false;
    if (tasks_.compare_exchange_weak(tasks, tasks + (uint64_t{1} << kNextShift) + 1, std::memory_order_acq_rel)) {
      task = next_task(tasks);
      return true;
    }
  }
}

void WorkerPool::finish(size_t count) {
  const uint64_t after = tasks_.fetch_sub(1, std::memory_order_acq_rel) - 1;
  if (tasks_running(after) == 0 && next_task(after) >= count) {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_.notify_one();
  }
}

void WorkerPool::work() {
  uint64_t seen = 0;  // the generation this worker last saw
  uint64_t published = 0;
  const auto newer = [&] {
    published = published_.load(std::memory_order_acquire);
    return (published >> kCountBits) != seen;
  };
  for (;;) {
    if (!spin_until(spin_, newer)) {
      std::unique_lock<std::mutex> lock(mutex_);
      started_.wait(lock, [&] { return stopping_ || newer(); });
      if (stopping_) return;
    }
    seen = published >> kCountBits;
    const size_t count = published & kCountMask;
    for (size_t task = 0; take(seen, count, task);) {
      call(task);
      finish(count);
    }
  }
}

void WorkerPool::run_erased(size_t count, void* context, Trampoline trampoline) {
  if (count > size()) throw std::logic_error("WorkerPool::run: more tasks than workers");
  if (count == 0) return;
  std::fill(failures_.begin(), failures_.end(), nullptr);
  context_ = context;
  trampoline_ = trampoline;
  uint64_t generation = 0;
  if (count > 1) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      generation = (published_.load(std::memory_order_relaxed) >> kCountBits) + 1;
      // Task 0 is the caller's; the workers take from task 1 on.
      tasks_.store((generation & 0xFFFFFFFF) << kGenerationShift | uint64_t{1} << kNextShift,
                   std::memory_order_release);
      published_.store(generation << kCountBits | count, std::memory_order_release);
    }
    started_.notify_all();
  }
  call(0);
  if (count > 1) {
    for (size_t task = 0; take(generation, count, task);) {
      call(task);
      finish(count);
    }
    const auto done = [&] { return tasks_running(tasks_.load(std::memory_order_acquire)) == 0; };
    if (!spin_until(spin_, done)) {
      std::unique_lock<std::mutex> lock(mutex_);
      finished_.wait(lock, done);
    }
  }
  for (const std::exception_ptr& failure : failures_) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace glint
