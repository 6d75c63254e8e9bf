#include "blendmetric/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <memory>
#include <system_error>

#include "blendmetric/io/input_error.h"

namespace blendmetric {
namespace {

std::filesystem::path temp_name(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  auto name = target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
              std::to_string(counter++);
  return target.parent_path() / name;
}

void fsync_path(const std::filesystem::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

bool is_stream_target(const std::filesystem::path& target) {
  // /dev/stdout or /dev/fd/N redirected to a file is still no place for a temporary
  // file and a rename: under /dev (but for the shared-memory file system /dev/shm) and
  // /proc every target is written in place.
  const std::string p = target.lexically_normal().string();
  if ((p.rfind("/dev/", 0) == 0 && p.rfind("/dev/shm/", 0) != 0) || p.rfind("/proc/", 0) == 0)
    return true;
  std::error_code ec;
  const auto type = std::filesystem::status(target, ec).type();
  using std::filesystem::file_type;
  return !ec && (type == file_type::character || type == file_type::block ||
                 type == file_type::fifo || type == file_type::socket);
}

namespace {

// The descriptor a path names directly, or -1: /dev/stdout, /dev/stderr, /dev/fd/N and
// /proc/self/fd/N.
int named_descriptor(const std::filesystem::path& target) {
  const std::string p = target.lexically_normal().string();
  if (p == "/dev/stdout") return 1;
  if (p == "/dev/stderr") return 2;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    if (p.size() <= prefix.size() || p.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = p.substr(prefix.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stoi(digits);
  }
  return -1;
}

}  // namespace

StreamTarget::StreamTarget(const std::filesystem::path& target) : target_(target) {
  if (const int fd = named_descriptor(target); fd >= 0) {
    if (::fcntl(fd, F_GETFL) == -1)
      throw InputError(target.string(), 0, "not an open file descriptor");
    fd_ = fd;
    return;
  }
  // Never O_CREAT: under /dev and /proc a name that is not there is an error, not a new
  // regular file (such as /dev/null.svg beside an output sent to /dev/null).
  fd_ = ::open(target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd_ < 0) {
    const int error = errno;
    throw InputError(target.string(), 0,
                     error == ENOENT
                         ? "no such device or stream (nothing is created there)"
                         : "cannot open for writing: " + std::string(std::strerror(error)));
  }
  owned_ = true;
}

StreamTarget::~StreamTarget() {
  if (owned_) ::close(fd_);
}

void StreamTarget::write(const std::string& content) {
  for (size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd_, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw InputError(target_.string(), 0,
                       "write failed: " + std::string(std::strerror(n < 0 ? errno : EIO)));
    }
    done += static_cast<size_t>(n);
  }
}

void write_to_stream_target(const std::filesystem::path& target, const std::string& content) {
  StreamTarget(target).write(content);
}

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), to_stream_(is_stream_target(target_)) {
  if (to_stream_) {
    out_ = &kept_;
    return;
  }
  temp_ = temp_name(target_);
  file_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!file_) throw InputError(target_.string(), 0, "cannot open for writing");
  out_ = &file_;
}

AtomicFile::~AtomicFile() {
  if (!committed_ && !to_stream_) {
    file_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  if (to_stream_) {
    if (OutputBatch* batch = OutputBatch::current()) {
      batch->add_stream(kept_.str(), target_);
    } else {
      write_to_stream_target(target_, kept_.str());
    }
    committed_ = true;
    return;
  }
  file_.flush();
  const bool ok = static_cast<bool>(file_);
  file_.close();
  if (!ok) throw InputError(target_.string(), 0, "write failed");
  fsync_path(temp_, O_RDONLY);
  if (OutputBatch* batch = OutputBatch::current()) {
    batch->add(temp_, target_);
    committed_ = true;  // the batch owns the temporary file now
    return;
  }
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) throw InputError(target_.string(), 0, "cannot rename into place: " + ec.message());
  committed_ = true;
  const auto dir =
      target_.parent_path().empty() ? std::filesystem::path(".") : target_.parent_path();
  fsync_path(dir, O_RDONLY | O_DIRECTORY);
}

namespace {
thread_local OutputBatch* current_batch = nullptr;
}  // namespace

OutputBatch::OutputBatch() : outer_(current_batch) { current_batch = this; }

OutputBatch::~OutputBatch() {
  current_batch = outer_;
  if (committed_) return;
  for (const Output& o : files_) {
    std::error_code ec;
    if (!o.temp.empty()) std::filesystem::remove(o.temp, ec);
  }
}

OutputBatch* OutputBatch::current() { return current_batch; }

void OutputBatch::add_stream(std::string content, const std::filesystem::path& target) {
  files_.push_back({{}, target, std::move(content)});
}

void OutputBatch::add(const std::filesystem::path& temp, const std::filesystem::path& target) {
  files_.push_back({temp, target, {}});
  std::error_code ec;
  if (std::filesystem::is_directory(target, ec)) {
    throw InputError(target.string(), 0, "is a folder; cannot write a file there");
  }
}

void OutputBatch::commit() {
  auto drop_from = [&](size_t i) {
    std::error_code ec;
    for (size_t j = i; j < files_.size(); ++j) {
      if (!files_[j].temp.empty()) std::filesystem::remove(files_[j].temp, ec);
    }
    committed_ = true;
  };
  // Every stream target is opened before anything is written or renamed, so one that
  // cannot be opened fails the batch with no output at all.
  std::vector<std::unique_ptr<StreamTarget>> streams(files_.size());
  for (size_t i = 0; i < files_.size(); ++i) {
    if (!files_[i].temp.empty()) continue;
    try {
      streams[i] = std::make_unique<StreamTarget>(files_[i].target);
    } catch (...) {
      drop_from(0);
      throw;
    }
  }
  for (size_t i = 0; i < files_.size(); ++i) {
    const Output& o = files_[i];
    if (o.temp.empty()) {
      try {
        streams[i]->write(o.content);
      } catch (...) {
        drop_from(i + 1);
        throw;
      }
      continue;
    }
    std::error_code ec;
    std::filesystem::rename(o.temp, o.target, ec);
    if (ec) {
      const std::string why = ec.message();
      drop_from(i);
      throw InputError(o.target.string(), 0, "cannot rename into place: " + why);
    }
    const auto dir =
        o.target.parent_path().empty() ? std::filesystem::path(".") : o.target.parent_path();
    fsync_path(dir, O_RDONLY | O_DIRECTORY);
  }
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write) {
  AtomicFile file(target);
  file.stream().precision(17);
  write(file.stream());
  file.commit();
}

}  // namespace blendmetric
