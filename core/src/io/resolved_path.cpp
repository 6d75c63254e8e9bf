#include "blendmetric/io/resolved_path.h"

namespace blendmetric {

std::filesystem::path resolved_path(const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path a = std::filesystem::absolute(p, ec);
  if (ec) return p.lexically_normal();
  std::filesystem::path c = std::filesystem::weakly_canonical(a, ec);
  if (ec) c = a.lexically_normal();
  // "face/" and "face" are one folder.
  if (!c.has_filename() && c.has_parent_path() && c != c.root_path()) c = c.parent_path();
  return c;
}

}  // namespace blendmetric
