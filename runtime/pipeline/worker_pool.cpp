// A fixed pool of workers woken by a generation counter. A draw runs its
// stages back to back, so waiting threads spin a little before they sleep:
// waking a sleeping thread costs far more than a stage's gap, most of all
// on virtual machines.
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

}  // namespace

WorkerPool::WorkerPool(int threads) {
  const size_t count = static_cast<size_t>(std::clamp<int>(threads, 1, static_cast<int>(kCountMask)));
  spin_ = count <= std::max(1u, std::thread::hardware_concurrency());
  failures_.resize(count);
  for (size_t worker = 1; worker < count; ++worker) threads_.emplace_back([this, worker] { work(worker); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  started_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void WorkerPool::call(size_t worker) {
  try {
    trampoline_(context_, worker);
  } catch (...) {
    failures_[worker] = std::current_exception();
  }
}

void WorkerPool::work(size_t worker) {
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
    if (worker >= (published & kCountMask)) continue;
    call(worker);
    if (running_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_.notify_one();
    }
  }
}

void WorkerPool::run_erased(size_t count, void* context, Trampoline trampoline) {
  if (count > size()) throw std::logic_error("WorkerPool::run: more tasks than workers");
  if (count == 0) return;
  std::fill(failures_.begin(), failures_.end(), nullptr);
  context_ = context;
  trampoline_ = trampoline;
  if (count > 1) {
    running_.store(count - 1, std::memory_order_relaxed);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const uint64_t generation = (published_.load(std::memory_order_relaxed) >> kCountBits) + 1;
      published_.store(generation << kCountBits | count, std::memory_order_release);
    }
    started_.notify_all();
  }
  call(0);
  if (count > 1 && !spin_until(spin_, [&] { return running_.load(std::memory_order_acquire) == 0; })) {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [&] { return running_.load(std::memory_order_acquire) == 0; });
  }
  for (const std::exception_ptr& failure : failures_) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace glint
