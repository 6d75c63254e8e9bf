#include "blendmetric/geometry/task_runner.h"

#include <algorithm>
#include <exception>

namespace blendmetric {

int hardware_threads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

struct TaskRunner::Batch {
  const std::function<void(int)>* task;
  int count;
  int started = 0, finished = 0;  // under mutex_
  std::exception_ptr error;
};

TaskRunner::TaskRunner(int threads) : threads_(threads > 1 ? threads : 1) {}

TaskRunner::~TaskRunner() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  for (auto& t : helpers_) t.join();
}

bool TaskRunner::pending() const {
  return std::any_of(batches_.begin(), batches_.end(),
                     [](const Batch* b) { return b->started < b->count; });
}

bool TaskRunner::run_one(std::unique_lock<std::mutex>& lock) const {
  // The newest run first: nested runs are what older ones wait for.
  for (auto it = batches_.rbegin(); it != batches_.rend(); ++it) {
    Batch* b = *it;
    if (b->started == b->count) continue;
    const int i = b->started++;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*b->task)(i);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !b->error) b->error = error;
    if (++b->finished == b->count) changed_.notify_all();
    return true;
  }
  return false;
}

void TaskRunner::help() const {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || pending(); });
    if (stopping_) return;
    run_one(lock);
  }
}

void TaskRunner::run(int count, const std::function<void(int)>& task) const {
  if (count <= 0) return;
  if (threads_ == 1 || count == 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  Batch batch{&task, count, 0, 0, nullptr};
  std::unique_lock lock(mutex_);
  while (static_cast<int>(helpers_.size()) < threads_ - 1)
    helpers_.emplace_back([this] { help(); });
  batches_.push_back(&batch);
  changed_.notify_all();
  while (batch.finished < batch.count) {
    if (run_one(lock)) continue;
    changed_.wait(lock, [&] { return batch.finished == batch.count || pending(); });
  }
  batches_.erase(std::find(batches_.begin(), batches_.end(), &batch));
  if (batch.error) std::rethrow_exception(batch.error);
}

}  // namespace blendmetric
