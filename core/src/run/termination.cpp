#include "blendmetric/run/termination.h"

namespace blendmetric {

const char* to_string(Termination t) {
  switch (t) {
    case Termination::kConverged:
      return "converged";
    case Termination::kCompleted:
      return "completed";
    case Termination::kIterationLimit:
      return "iteration limit";
    case Termination::kCancelled:
      return "cancelled";
    case Termination::kFailed:
      break;
  }
  return "failed";
}

}  // namespace blendmetric
