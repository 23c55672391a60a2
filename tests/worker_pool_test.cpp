// WorkerPool: the threads a draw's bands and tiles run on.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

#include "runtime/pipeline/worker_pool.h"

namespace glint {
namespace {

// Each worker index runs once per run, on distinct threads, and a task's
// exception reaches the caller without breaking the pool.
TEST(WorkerPool, RunsEachWorkerOnceAndPassesOnExceptions) {
  WorkerPool pool(3);
  EXPECT_EQ(pool.size(), 3u);
  for (int round = 0; round < 200; ++round) {
    std::atomic<int> runs[3] = {0, 0, 0};
    std::thread::id ids[3];
    auto task = [&](size_t worker) {
      ++runs[worker];
      ids[worker] = std::this_thread::get_id();
    };
    const size_t count = 1 + static_cast<size_t>(round % 3);
    pool.run(count, task);
    for (size_t w = 0; w < 3; ++w) EXPECT_EQ(runs[w].load(), w < count ? 1 : 0) << "round " << round;
    EXPECT_EQ(ids[0], std::this_thread::get_id());
    if (count == 3) {
      EXPECT_NE(ids[1], ids[0]);
      EXPECT_NE(ids[2], ids[1]);
    }
  }
  auto failing = [](size_t worker) {
    if (worker == 2) throw std::runtime_error("worker 2 failed");
  };
  EXPECT_THROW(pool.run(3, failing), std::runtime_error);
  std::atomic<int> after{0};
  auto counting_task = [&](size_t) { ++after; };
  pool.run(3, counting_task);
  EXPECT_EQ(after.load(), 3);
  EXPECT_THROW(pool.run(4, counting_task), std::logic_error);
}

}  // namespace
}  // namespace glint
