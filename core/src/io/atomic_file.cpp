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

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(temp_name(target_)) {
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(target_.string(), 0, "cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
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
  for (const auto& [temp, target] : files_) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
  }
}

OutputBatch* OutputBatch::current() { return current_batch; }

void OutputBatch::add(const std::filesystem::path& temp, const std::filesystem::path& target) {
  files_.emplace_back(temp, target);
  std::error_code ec;
  if (std::filesystem::is_directory(target, ec)) {
    throw InputError(target.string(), 0, "is a folder; cannot write a file there");
  }
}

void OutputBatch::commit() {
  for (size_t i = 0; i < files_.size(); ++i) {
    std::error_code ec;
    std::filesystem::rename(files_[i].first, files_[i].second, ec);
    if (ec) {
      const std::string why = ec.message();
      for (size_t j = i; j < files_.size(); ++j) std::filesystem::remove(files_[j].first, ec);
      committed_ = true;
      throw InputError(files_[i].second.string(), 0, "cannot rename into place: " + why);
    }
    const auto dir = files_[i].second.parent_path().empty() ? std::filesystem::path(".")
                                                            : files_[i].second.parent_path();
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
