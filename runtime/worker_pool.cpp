// A fixed pool of workers woken by a generation counter.
#include "runtime/worker_pool.h"

#include <algorithm>
#include <stdexcept>

namespace glint {

WorkerPool::WorkerPool(int threads) {
  const size_t count = static_cast<size_t>(std::max(threads, 1));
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
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      started_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      if (worker >= count_) continue;
    }
    call(worker);
    std::lock_guard<std::mutex> lock(mutex_);
    if (--running_ == 0) finished_.notify_one();
  }
}

void WorkerPool::run_erased(size_t count, void* context, Trampoline trampoline) {
  if (count > size()) throw std::logic_error("WorkerPool::run: more tasks than workers");
  if (count == 0) return;
  std::fill(failures_.begin(), failures_.end(), nullptr);
  context_ = context;
  trampoline_ = trampoline;
  if (count > 1) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count_ = count;
      running_ = count - 1;
      ++generation_;
    }
    started_.notify_all();
  }
  call(0);
  if (count > 1) {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [&] { return running_ == 0; });
  }
  for (const std::exception_ptr& failure : failures_) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace glint
