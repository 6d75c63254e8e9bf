// Atomic file output: everything is written to a temporary file beside the target and
// renamed over it only on commit(), so a failed or interrupted run never leaves a
// partial output file behind.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace blendmetric {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, fsyncs and renames onto the target. Throws InputError naming the target
  // when the file cannot be written.
  void commit();

 private:
  std::filesystem::path target_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes a whole file atomically through `write`, which fills the stream.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write);

}  // namespace blendmetric
