#include "blendmetric/geometry/task_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace blendmetric {
namespace {

TEST(TaskRunner, RunsEveryTaskExactlyOnce) {
  for (int threads : {1, 2, 4}) {
    TaskRunner runner(threads);
    for (int count : {0, 1, 3, 1000}) {
      std::vector<std::atomic<int>> hits(static_cast<size_t>(count));
      runner.run(count, [&](int i) { ++hits[static_cast<size_t>(i)]; });
      for (int i = 0; i < count; ++i)
        EXPECT_EQ(hits[static_cast<size_t>(i)].load(), 1) << threads << " threads, task " << i;
    }
  }
}

TEST(TaskRunner, UsesAtMostItsThreadsAndMoreThanOne) {
  TaskRunner runner(2);
  std::atomic<int> running{0}, most{0};
  runner.run(64, [&](int) {
    const int now = ++running;
    for (int m = most.load(); now > m && !most.compare_exchange_weak(m, now);) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    --running;
  });
  EXPECT_LE(most.load(), 2);
  EXPECT_EQ(most.load(), 2);  // 64 tasks of 2 ms: the helper takes some
}

TEST(TaskRunner, NestedRunsShareTheThreads) {
  TaskRunner runner(2);
  std::atomic<int> inner{0}, running{0}, most{0};
  runner.run(3, [&](int) {
    runner.run(10, [&](int) {
      const int now = ++running;
      for (int m = most.load(); now > m && !most.compare_exchange_weak(m, now);) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      --running;
      ++inner;
    });
  });
  EXPECT_EQ(inner.load(), 30);
  EXPECT_LE(most.load(), 2);  // no thread beyond the two, however deep
}

TEST(TaskRunner, RethrowsATasksExceptionAfterTheOthersFinish) {
  TaskRunner runner(2);
  std::atomic<int> done{0};
  EXPECT_THROW(runner.run(20,
                          [&](int i) {
                            if (i == 5) throw std::runtime_error("task 5");
                            ++done;
                          }),
               std::runtime_error);
  EXPECT_EQ(done.load(), 19);
  // And the runner still works.
  std::atomic<int> again{0};
  runner.run(4, [&](int) { ++again; });
  EXPECT_EQ(again.load(), 4);
}

}  // namespace
}  // namespace blendmetric
