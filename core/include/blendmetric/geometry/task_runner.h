// Runs independent tasks of one computation on up to a given number of threads. The
// algorithms that can split their work (normal-cycle curvature over its vertices,
// saliency over its sigmas) take an optional runner, so the caller decides how many
// threads one computation may use: none by default, since callers that process many
// meshes already run one computation per thread. Every task writes its own outputs, so
// results do not depend on the number of threads or the schedule.
//
// Runs may nest (a task may call run()): a thread waiting for its tasks to finish runs
// pending tasks of any run meanwhile, so nested work shares the same threads instead of
// starting more, and no thread idles while work is pending.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace blendmetric {

// The machine's hardware threads, at least 1 (std::thread::hardware_concurrency() may
// report 0): the number a single computation that owns the machine uses.
int hardware_threads();

class TaskRunner {
 public:
  // threads: the most threads working at once, the callers' own included (>= 1; 0 or
  // less means 1). The threads - 1 helpers start on the first run() and stay until
  // destruction.
  explicit TaskRunner(int threads = 1);
  ~TaskRunner();
  TaskRunner(const TaskRunner&) = delete;
  TaskRunner& operator=(const TaskRunner&) = delete;

  int threads() const { return threads_; }
  // Calls task(i) for every i in [0, count), each exactly once, in index order of
  // starting (put the longest first), on the calling thread and the helpers; returns when
  // all have finished. The first exception a task throws is rethrown here.
  void run(int count, const std::function<void(int)>& task) const;

 private:
  struct Batch;
  bool run_one(std::unique_lock<std::mutex>& lock) const;  // a pending task, if any (lock held)
  bool pending() const;
  void help() const;

  // A runner is shared by const pointer (in options structs); running changes only this
  // scheduling state.
  int threads_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  mutable std::vector<Batch*> batches_;  // runs in progress, oldest first
  mutable std::vector<std::thread> helpers_;
  bool stopping_ = false;
};

}  // namespace blendmetric
