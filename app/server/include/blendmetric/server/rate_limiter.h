// Token buckets per key (a client address, a worker id): `rate` requests a second on
// average with bursts of `burst`. Thread-safe; idle keys are forgotten.
#pragma once

#include <mutex>
#include <string>
#include <unordered_map>

namespace blendmetric::server {

class RateLimiter {
 public:
  RateLimiter(double rate, double burst) : rate_(rate), burst_(burst) {}
  // Takes one token for `key` at time `now` (seconds); false when the bucket is empty.
  bool allow(const std::string& key, double now);

 private:
  struct Bucket {
    double tokens, last;
  };
  double rate_, burst_;
  std::mutex mutex_;
  std::unordered_map<std::string, Bucket> buckets_;
  double last_prune_ = 0;
};

}  // namespace blendmetric::server
