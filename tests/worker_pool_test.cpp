// WorkerPool: the threads a draw's bands and tiles run on.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

#include "runtime/pipeline/worker_pool.h"

namespace glint {
namespace {

// Each task runs once per run, task 0 on the caller, and a task's
// exception reaches the caller without breaking the pool.
TEST(WorkerPool, RunsEachTaskOnceAndPassesOnExceptions) {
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

// Tasks are taken, by the workers or by the caller when they are late: a
// run returns only when every task has ended, each ran once, and no task
// ran on two threads at once, whatever the tasks' lengths.
TEST(WorkerPool, ARunEndsWhenEveryTakenTaskHasEnded) {
  WorkerPool pool(4);
  uint64_t state = 7;
  for (int round = 0; round < 3000; ++round) {
    const size_t count = 1 + static_cast<size_t>(round % 4);
    std::atomic<int> started[4] = {0, 0, 0, 0}, ended[4] = {0, 0, 0, 0};
    int spins[4];
    for (int& spin : spins) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      spin = static_cast<int>((state >> 33) % 2000);
    }
    auto task = [&](size_t worker) {
      ++started[worker];
      volatile int sink = 0;
      for (int i = 0; i < spins[worker]; ++i) sink = sink + i;
      ++ended[worker];
    };
    pool.run(count, task);
    for (size_t w = 0; w < 4; ++w) {
      ASSERT_EQ(started[w].load(), w < count ? 1 : 0) << "round " << round << " task " << w;
      ASSERT_EQ(ended[w].load(), w < count ? 1 : 0) << "round " << round << " task " << w;
    }
  }
}

}  // namespace
}  // namespace glint
