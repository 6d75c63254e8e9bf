// Dawid-Skene aggregation (Dawid & Skene 1979) of binary triplet votes: EM over the
// unknown true answer of each triplet and each worker's confusion.
//
// Orientation. Each triplet has a canonical orientation (ref, A, C) but a worker sees a
// showing, possibly with A and C exchanged, and answers "panel A" or "panel C". A
// worker's error pattern belongs to what they see (e.g. a habit of picking the left
// panel), not to our canonical order, so each worker's confusion is modelled in the
// shown frame: p_first = P(picks panel A | the closer face is in panel A) and
// p_second = P(picks panel C | the closer face is in panel C) (the "two-coin" model). A
// vote's likelihood under "canonical A is closer" uses p_first when the showing was not
// swapped and p_second when it was. The one-coin model ties p_first = p_second = the
// worker's accuracy. Either way relabelling the canonical A and C of a triplet leaves
// every estimate unchanged.
#pragma once

#include <vector>

namespace blendmetric {

struct BinaryVote {
  int item = 0;          // triplet index, 0..num_items-1
  int worker = 0;        // worker index, 0..num_workers-1
  bool swapped = false;  // shown with canonical A and C exchanged
  bool chose_a = false;  // picked the SHOWN panel A
};

struct DawidSkeneOptions {
  bool two_coin = true;  // false: one accuracy per worker
  int max_iterations = 200;
  double tolerance = 1e-7;  // stop when no posterior moves by more than this
  // Beta(prior_correct, prior_wrong) prior on each accuracy parameter (MAP estimate);
  // keeps a worker with few votes away from 0 and 1 and mildly favours better than chance.
  double prior_correct = 2.0, prior_wrong = 1.0;
};

struct WorkerConfusion {
  double p_first = 0.5;   // P(correct | closer face shown in panel A)
  double p_second = 0.5;  // P(correct | closer face shown in panel C)
  int votes = 0;
  double accuracy() const { return 0.5 * (p_first + p_second); }  // balanced accuracy
};

struct DawidSkeneResult {
  std::vector<double> posterior_a;  // per item: P(canonical A is closer | votes); 0.5 if no votes
  std::vector<WorkerConfusion> workers;
  double prior_a = 0.5;  // estimated share of items whose canonical A is closer
  int iterations = 0;
  bool converged = false;
};

// Runs EM from the majority-vote posteriors (vote shares), so the solution is the one
// near majority vote, not its label-flipped mirror.
//
// Inputs:
//   num_items, num_workers  sizes of the index ranges used by `votes`
//   votes                   one entry per vote
//   options                 see DawidSkeneOptions
// Outputs:
//   posteriors per item, confusion per worker (votes = 0 and 0.5/0.5 for an unused
//   index), the class prior and the iteration count.
// Throws std::invalid_argument on an index out of range.
DawidSkeneResult dawid_skene(int num_items, int num_workers, const std::vector<BinaryVote>& votes,
                             const DawidSkeneOptions& options = {});

}  // namespace blendmetric
