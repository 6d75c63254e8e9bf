#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace blendmetric::cli {

Progress::Progress(std::string label, long total)
    : label_(std::move(label)),
      total_(total),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() {
  if (tty_) std::fprintf(stderr, "\r\033[K");
}

void Progress::step(long done) {
  if (!tty_ || total_ <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(50)) return;
  last_ = now;
  const int width = 30;
  const int fill = static_cast<int>(width * done / total_);
  const double secs = std::chrono::duration<double>(now - start_).count();
  const double eta =
      done > 0 ? secs * static_cast<double>(total_ - done) / static_cast<double>(done) : 0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %ld/%ld  %.1fs elapsed, %.1fs left", label_.c_str(), fill,
               "##############################", width - fill, "", done, total_, secs, eta);
  std::fflush(stderr);
}

}  // namespace blendmetric::cli
