#include "blendmetric/experiment/response_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "blendmetric/io/input_error.h"

namespace blendmetric {

ResponseLog::ResponseLog(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code ec;
  const bool fresh =
      !std::filesystem::exists(path_, ec) || std::filesystem::file_size(path_, ec) == 0;
  if (!fresh) {
    std::ifstream in(path_);
    std::string header;
    std::getline(in, header);
    if (!header.empty() && header.back() == '\r') header.pop_back();
    if (header != kResponsesHeader) {
      throw InputError(
          path_.string(), 1,
          "not a responses file (header differs from '" + std::string(kResponsesHeader) + "')");
    }
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(path_.string(), 0,
                     std::string("cannot open for appending: ") + std::strerror(errno));
  if (fresh) write_all(std::string(kResponsesHeader) + "\n");
}

ResponseLog::~ResponseLog() {
  if (fd_ >= 0) ::close(fd_);
}

void ResponseLog::write_all(const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw InputError(path_.string(), 0, std::string("write failed: ") + std::strerror(errno));
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd_) != 0)
    throw InputError(path_.string(), 0, std::string("fsync failed: ") + std::strerror(errno));
}

void ResponseLog::append(const Response& response) {
  write_all(format_response_row(response) + "\n");
}

}  // namespace blendmetric
