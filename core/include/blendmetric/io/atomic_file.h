// Atomic file output: everything is written to a temporary file beside the target and
// renamed over it only on commit(), so a failed or interrupted run never leaves a
// partial output file behind. A target that is a stream rather than a file — a
// character device, FIFO or socket, such as /dev/stdout, /dev/null or a named pipe —
// cannot be renamed over (that would replace the device node with a file): its
// output is kept in memory and written to it on commit, so it too sees nothing of a
// run that fails.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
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

  std::ostream& stream() { return *out_; }
  // Flushes, fsyncs and renames onto the target (a stream target: writes the kept
  // output to it). Throws InputError naming the target when it cannot be written.
  void commit();

 private:
  std::filesystem::path target_, temp_;
  bool to_stream_ = false;  // the target is a device, FIFO or socket
  std::ofstream file_;
  std::ostringstream kept_;
  std::ostream* out_ = nullptr;
  bool committed_ = false;
};

// Whether `target` is a stream (character or block device, FIFO or socket, symbolic
// links followed) rather than a regular file or folder, or lies under /dev (not
// /dev/shm) or /proc (/dev/stdout redirected to a file).
bool is_stream_target(const std::filesystem::path& target);
// A stream target open for writing. /dev/stdout, /dev/stderr, /dev/fd/N and
// /proc/self/fd/N write to that descriptor itself (its offset and append mode shared, as
// a shell's redirection set them); any other target is opened without being created, so
// a name under /dev or /proc that is not there is an error, never a new regular file.
// Throws InputError naming the target when it cannot be opened or written.
class StreamTarget {
 public:
  explicit StreamTarget(const std::filesystem::path& target);
  ~StreamTarget();
  StreamTarget(const StreamTarget&) = delete;
  StreamTarget& operator=(const StreamTarget&) = delete;
  void write(const std::string& content);

 private:
  std::filesystem::path target_;
  int fd_ = -1;
  bool owned_ = false;
};

// Writes `content` to a stream target (StreamTarget); throws InputError naming it on
// failure.
void write_to_stream_target(const std::filesystem::path& target, const std::string& content);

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
  // Opens every stream target (if one cannot be opened, nothing is written), then renames
  // every file into place and writes every stream, in the order they were committed.
  void commit();
  // For AtomicFile: takes over a written temporary file.
  void add(const std::filesystem::path& temp, const std::filesystem::path& target);
  // For AtomicFile: the output for a stream target, written to it on commit().
  void add_stream(std::string content, const std::filesystem::path& target);
  static OutputBatch* current();

 private:
  struct Output {
    std::filesystem::path temp, target;  // temp empty: a stream target
    std::string content;
  };
  std::vector<Output> files_;
  OutputBatch* outer_;
  bool committed_ = false;
};

}  // namespace blendmetric
