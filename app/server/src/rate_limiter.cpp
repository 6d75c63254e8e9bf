#include "blendmetric/server/rate_limiter.h"

#include <algorithm>

namespace blendmetric::server {

bool RateLimiter::allow(const std::string& key, double now) {
  std::lock_guard lock(mutex_);
  if (now - last_prune_ > 60) {
    // A bucket idle long enough to be full again carries no state.
    for (auto it = buckets_.begin(); it != buckets_.end();) {
      it = now - it->second.last > burst_ / rate_ ? buckets_.erase(it) : std::next(it);
    }
    last_prune_ = now;
  }
  auto [it, fresh] = buckets_.try_emplace(key, Bucket{burst_, now});
  Bucket& b = it->second;
  if (!fresh) b.tokens = std::min(burst_, b.tokens + (now - b.last) * rate_);
  b.last = now;
  if (b.tokens < 1) return false;
  b.tokens -= 1;
  return true;
}

}  // namespace blendmetric::server
