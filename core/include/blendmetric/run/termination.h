// How a long-running call ended, as its summary reports it beside a message.
#pragma once

namespace blendmetric {

enum class Termination {
  kConverged,       // an iterative solver met its tolerance
  kCompleted,       // a pipeline did all its work (no tolerance involved)
  kIterationLimit,  // stopped at its iteration limit; the answer is the best so far
  kCancelled,       // RunControl::cancel was set; the answer is the best so far
  kFailed,          // no answer
};

// "converged", "completed", "iteration limit", "cancelled", "failed".
const char* to_string(Termination t);

}  // namespace blendmetric
