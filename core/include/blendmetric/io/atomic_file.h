// Atomic file output: everything is written to a temporary file beside the target and
// renamed over it only on commit(), so a failed or interrupted run never leaves a
// partial output file behind.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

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

// A run's outputs together or not at all. While an OutputBatch is alive on a thread,
// every AtomicFile committed there is written and fsynced but only renamed into place
// by the batch's commit(); a target that is an existing folder fails at once, before any
// rename. Destroyed without commit() (an exception on the way), the batch removes every
// temporary file, so no output of the run appears.
class OutputBatch {
 public:
  OutputBatch();
  ~OutputBatch();
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  // Renames every file into place, in the order they were committed.
  void commit();
  // For AtomicFile: takes over a written temporary file.
  void add(const std::filesystem::path& temp, const std::filesystem::path& target);
  static OutputBatch* current();

 private:
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> files_;  // temp, target
  OutputBatch* outer_;
  bool committed_ = false;
};

}  // namespace blendmetric
