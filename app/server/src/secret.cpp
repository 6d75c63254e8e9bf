#include "blendmetric/server/secret.h"

#include <mutex>
#include <random>

namespace blendmetric::server {

std::string random_hex(int bytes) {
  static std::mutex m;
  static std::random_device device;
  std::lock_guard lock(m);
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (int i = 0; i < bytes; ++i) {
    const unsigned v = device() & 0xffu;
    s += digits[v >> 4];
    s += digits[v & 15u];
  }
  return s;
}

bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace blendmetric::server
