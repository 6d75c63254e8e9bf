// A one-line progress bar on stderr, shown only when stderr is a terminal.
#pragma once

#include <chrono>
#include <string>

namespace blendmetric::cli {

class Progress {
 public:
  Progress(std::string label, long total);
  ~Progress();           // finishes the line
  void step(long done);  // redraws at most ~20 times a second

 private:
  std::string label_;
  long total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace blendmetric::cli
