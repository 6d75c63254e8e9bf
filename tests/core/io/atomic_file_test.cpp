// Atomic outputs: a file appears whole or not at all; a stream target (a device, a FIFO)
// gets the output written to it and stays what it was.
#include "blendmetric/io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <unistd.h>
#include "blendmetric/io/input_error.h"

#include "support/cli_runner.h"

namespace blendmetric {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// No file but the target itself in `dir`.
void expect_only(const fs::path& dir, const std::string& name) {
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string(), name) << "left behind: " << e.path();
}

TEST(AtomicFile, AFileAppearsWholeOnCommitAndNotAtAllWithout) {
  testing::TempDir dir;
  const fs::path target = dir / "out.txt";
  {
    AtomicFile f(target);
    f.stream() << "half";
    EXPECT_FALSE(fs::exists(target));
  }  // not committed
  EXPECT_FALSE(fs::exists(target));
  expect_only(dir.path(), "none");
  write_file_atomically(target, [](std::ostream& o) { o << "whole"; });
  EXPECT_EQ(read_all(target), "whole");
  expect_only(dir.path(), "out.txt");
}

TEST(AtomicFile, ADeviceStaysADevice) {
  ASSERT_TRUE(is_stream_target("/dev/null"));
  EXPECT_FALSE(is_stream_target("/etc/hostname"));
  EXPECT_FALSE(is_stream_target("/nonexistent/x"));
  EXPECT_TRUE(is_stream_target("/dev/fd/1"));          // whatever it is redirected to
  EXPECT_FALSE(is_stream_target("/dev/shm/out.csv"));  // a file system: renamed as usual
  write_file_atomically("/dev/null", [](std::ostream& o) { o << "discarded"; });
  EXPECT_EQ(fs::status("/dev/null").type(), fs::file_type::character);
  EXPECT_FALSE(fs::exists("/dev/null.tmp." + std::to_string(::getpid()) + ".0"));
}

// A named pipe: the reader gets the whole output, once the run commits, and the pipe
// is still a pipe (renaming a file over it would have replaced it).
TEST(AtomicFile, APipeGetsTheOutputOnCommit) {
  testing::TempDir dir;
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = read_all(fifo); });
  {
    OutputBatch batch;
    write_file_atomically(fifo, [](std::ostream& o) { o << "line 1\nline 2\n"; });
    write_file_atomically(dir / "beside.txt", [](std::ostream& o) { o << "x"; });
    batch.commit();
  }
  reader.join();
  EXPECT_EQ(got, "line 1\nline 2\n");
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
  EXPECT_EQ(read_all(dir / "beside.txt"), "x");
}

// A batch that fails before commit writes nothing to a stream target either.
TEST(AtomicFile, AFailedBatchWritesNothingToAStream) {
  testing::TempDir dir;
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    OutputBatch batch;
    write_file_atomically(fifo, [](std::ostream& o) { o << "never"; });
    throw std::runtime_error("the run fails");
  } catch (const std::runtime_error&) {
  }
  // Nothing was opened on the pipe: opening it for reading without blocking sees no
  // writer and no data.
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  char c;
  EXPECT_EQ(::read(fd, &c, 1), 0);
  ::close(fd);
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
}

// A batch whose second stream target cannot be opened writes nothing to the first: every
// stream is opened before any is written.
TEST(AtomicFile, ABatchWithAStreamThatCannotBeOpenedWritesNoStream) {
  testing::TempDir dir;
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got = "(not read)";
  std::thread reader([&] { got = read_all(fifo); });
  const fs::path missing = "/dev/blendmetric-test-no-such-device-" + std::to_string(::getpid());
  std::string error;
  try {
    OutputBatch batch;
    write_file_atomically(fifo, [](std::ostream& o) { o << "never"; });
    write_file_atomically(missing, [](std::ostream& o) { o << "never"; });
    batch.commit();
  } catch (const InputError& e) {
    error = e.what();
  }
  reader.join();
  EXPECT_EQ(got, "");
  EXPECT_EQ(error, missing.string() + ": no such device or stream (nothing is created there)");
  EXPECT_FALSE(fs::exists(fs::symlink_status(missing)));
}

// Under /dev nothing is ever created: a name that is not there is an error (before, a
// matrix sent to /dev/null left a regular file /dev/null.svg beside it when run as root).
TEST(AtomicFile, NoFileIsCreatedUnderDev) {
  const fs::path missing = "/dev/null.blendmetric-test-" + std::to_string(::getpid());
  EXPECT_THROW(write_file_atomically(missing, [](std::ostream& o) { o << "x"; }), InputError);
  EXPECT_FALSE(fs::exists(fs::symlink_status(missing)));
}

// /dev/fd/N is the open descriptor itself: a file opened for appending keeps what it had
// (reopening the path would truncate it, as `cmd -o /dev/stdout >> log` must not).
TEST(AtomicFile, AnOpenDescriptorIsWrittenWhereItStands) {
  testing::TempDir dir;
  const fs::path log = dir / "log.txt";
  testing::write_text(log, "before\n");
  const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(fd, 0);
  write_file_atomically("/dev/fd/" + std::to_string(fd), [](std::ostream& o) { o << "one\n"; });
  write_to_stream_target("/proc/self/fd/" + std::to_string(fd), "two\n");
  ::close(fd);
  EXPECT_EQ(read_all(log), "before\none\ntwo\n");
  EXPECT_EQ(fs::status(log).type(), fs::file_type::regular);
  EXPECT_THROW(write_to_stream_target("/dev/fd/987654", "x"), InputError);
}

}  // namespace
}  // namespace blendmetric
