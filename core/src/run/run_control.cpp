#include "blendmetric/run/run_control.h"

namespace blendmetric {

RunControl RunControl::part(double from, double to, const std::string& stage) const {
  RunControl p;
  p.cancel = cancel;
  if (progress) {
    p.progress = [outer = progress, from, to, stage](const std::string& inner, double f) {
      outer(stage.empty() ? inner : stage, from + (to - from) * f);
    };
  }
  return p;
}

}  // namespace blendmetric
