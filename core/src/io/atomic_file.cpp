#include "blendmetric/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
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

void write_to_stream_target(const std::filesystem::path& target, const std::string& content) {
  std::ofstream out(target, std::ios::binary);
  if (!out) throw InputError(target.string(), 0, "cannot open for writing");
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.flush();
  if (!out) throw InputError(target.string(), 0, "write failed");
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
  for (size_t i = 0; i < files_.size(); ++i) {
    const Output& o = files_[i];
    if (o.temp.empty()) {
      try {
        write_to_stream_target(o.target, o.content);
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
