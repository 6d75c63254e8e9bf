#include "blendmetric/rig/rig_fingerprint.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace blendmetric {
namespace {

class Fnv1a64 {
 public:
  void byte(std::uint8_t b) {
    hash_ ^= b;
    hash_ *= 0x100000001b3ULL;
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) byte(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

// Coordinates far outside any mesh (or non-finite) map to one sentinel instead of an
// undefined llround.
std::uint64_t quantise(double x) {
  constexpr double kScale = 1e6, kLimit = 9e18;
  const double scaled = std::round(x * kScale);
  if (!std::isfinite(scaled) || std::abs(scaled) > kLimit)
    return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(scaled));
}

std::string hex(std::uint64_t value) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 0; i < 16; ++i) out[15 - i] = kHex[(value >> (4 * i)) & 0xf];
  return out;
}

}  // namespace

std::string rig_fingerprint(const Rig& rig) {
  Fnv1a64 h;
  h.u64(static_cast<std::uint64_t>(rig.num_vertices()));
  h.u64(static_cast<std::uint64_t>(rig.num_targets()));
  for (const auto& name : rig.target_names) {
    h.u64(name.size());
    for (char c : name) h.byte(static_cast<std::uint8_t>(c));
  }
  const Positions& v = rig.neutral.vertices;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    for (int c = 0; c < 3; ++c) h.u64(quantise(v(i, c)));
  }
  return hex(h.value());
}

std::string mesh_fingerprint(const Rig& rig) {
  Fnv1a64 h;
  h.u64(static_cast<std::uint64_t>(rig.num_vertices()));
  const Triangles& t = rig.neutral.triangles;
  h.u64(static_cast<std::uint64_t>(t.rows()));
  for (Eigen::Index i = 0; i < t.size(); ++i)
    h.u64(static_cast<std::uint64_t>(static_cast<std::uint32_t>(t.data()[i])));
  const std::vector<int> region = feature_vertices(rig);
  h.u64(region.size());
  for (int v : region) h.u64(static_cast<std::uint64_t>(v));
  return hex(h.value());
}

}  // namespace blendmetric
