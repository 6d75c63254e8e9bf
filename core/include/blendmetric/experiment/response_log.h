// A responses.csv that grows one answer at a time and never loses an acknowledged one:
// each row is appended, flushed and fsynced before append() returns (Studio judge mode).
#pragma once

#include <filesystem>

#include "blendmetric/experiment/responses.h"

namespace blendmetric {

// One data row of responses.csv (no newline), as write_responses() writes it.
std::string format_response_row(const Response& response);

class ResponseLog {
 public:
  // Opens `path` for appending, writing the header when the file is new or empty. An
  // existing file must start with the responses header (InputError naming it otherwise).
  explicit ResponseLog(std::filesystem::path path);
  ~ResponseLog();
  ResponseLog(const ResponseLog&) = delete;
  ResponseLog& operator=(const ResponseLog&) = delete;

  // Appends one row and makes it durable (write + fsync). Throws InputError on failure.
  void append(const Response& response);
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_all(const std::string& text);

  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace blendmetric
