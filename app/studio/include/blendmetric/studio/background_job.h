// One piece of long work off the UI thread, with progress and cancel: the Studio shows a
// progress bar and a Cancel button while it runs (distance matrices, fits).
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace blendmetric::studio {

struct JobControl {
  std::atomic<double> progress{0.0};  // 0..1, set by the work
  std::atomic<bool> cancel{false};    // set by the UI; the work checks it and returns
};

class BackgroundJob {
 public:
  BackgroundJob() = default;
  ~BackgroundJob() { stop(); }
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;

  // Starts `work` on a thread (cancelling and joining any earlier job). `done` runs on
  // the UI thread from poll() once the work returned without being cancelled;
  // `cancelled` (may be empty) once it returned after cancel() (not after stop(), which
  // replaces or ends the job silently).
  void start(std::string label, std::function<void(JobControl&)> work, std::function<void()> done,
             std::function<void()> cancelled = {}) {
    stop();
    label_ = std::move(label);
    done_ = std::move(done);
    cancelled_ = std::move(cancelled);
    error_.clear();
    control_.progress = 0;
    control_.cancel = false;
    finished_ = false;
    running_ = true;
    thread_ = std::thread([this, work = std::move(work)] {
      try {
        work(control_);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = e.what();
      }
      finished_ = true;
    });
  }
  // Call once a frame: joins a finished job and runs its `done` (or `cancelled`; neither
  // when it failed). Returns true when a job finished this call.
  bool poll() {
    if (!running_ || !finished_) return false;
    if (thread_.joinable()) thread_.join();
    running_ = false;
    if (!error().empty()) return true;
    if (!control_.cancel && done_) done_();
    if (control_.cancel && cancelled_) cancelled_();
    return true;
  }
  void cancel() { control_.cancel = true; }
  // Cancels and waits.
  void stop() {
    if (thread_.joinable()) {
      control_.cancel = true;
      thread_.join();
    }
    running_ = false;
  }
  // Blocks until the running job finished and ran its `done` (tests, screenshots).
  void wait() {
    if (thread_.joinable()) thread_.join();
    finished_ = true;
    poll();
  }
  bool running() const { return running_; }
  double progress() const { return control_.progress; }
  const std::string& label() const { return label_; }
  std::string error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }

 private:
  std::string label_;
  std::function<void()> done_, cancelled_;
  JobControl control_;
  std::atomic<bool> finished_{false};
  bool running_ = false;
  mutable std::mutex mutex_;
  std::string error_;
  std::thread thread_;
};

}  // namespace blendmetric::studio
