#include "blendmetric/experiment/dawid_skene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace blendmetric {
namespace {

// A probability kept strictly inside (0, 1) so logs stay finite.
double clamp_p(double p) { return std::clamp(p, 1e-9, 1.0 - 1e-9); }

}  // namespace

DawidSkeneResult dawid_skene(int num_items, int num_workers, const std::vector<BinaryVote>& votes,
                             const DawidSkeneOptions& o) {
  if (num_items < 0 || num_workers < 0) throw std::invalid_argument("dawid_skene: negative size");
  if (!(o.prior_correct >= 1 && o.prior_wrong >= 1)) {
    throw std::invalid_argument("dawid_skene: Beta prior counts must be >= 1");
  }
  for (const BinaryVote& v : votes) {
    if (v.item < 0 || v.item >= num_items || v.worker < 0 || v.worker >= num_workers) {
      throw std::invalid_argument("dawid_skene: vote index out of range");
    }
  }
  DawidSkeneResult res;
  res.workers.assign(num_workers, WorkerConfusion{});
  // Initial posteriors: canonical-A vote share.
  std::vector<double> count(num_items, 0), for_a(num_items, 0);
  for (const BinaryVote& v : votes) {
    count[v.item] += 1;
    for_a[v.item] += (v.chose_a != v.swapped) ? 1 : 0;  // canonical A chosen
    ++res.workers[v.worker].votes;
  }
  std::vector<double>& q = res.posterior_a;
  q.assign(num_items, 0.5);
  for (int i = 0; i < num_items; ++i) {
    if (count[i] > 0) q[i] = for_a[i] / count[i];
  }
  const double a0 = o.prior_correct - 1, b0 = o.prior_wrong - 1;  // MAP pseudo-counts
  std::vector<double> hit1(num_workers), n1(num_workers), hit2(num_workers), n2(num_workers);
  std::vector<double> log_odds(num_items);
  for (res.iterations = 1; res.iterations <= o.max_iterations; ++res.iterations) {
    // M-step: expected correct answers in each shown position, per worker.
    std::fill(hit1.begin(), hit1.end(), 0.0);
    std::fill(n1.begin(), n1.end(), 0.0);
    std::fill(hit2.begin(), hit2.end(), 0.0);
    std::fill(n2.begin(), n2.end(), 0.0);
    for (const BinaryVote& v : votes) {
      // t = P(the closer face was shown in panel A)
      const double t = v.swapped ? 1.0 - q[v.item] : q[v.item];
      n1[v.worker] += t;
      n2[v.worker] += 1.0 - t;
      if (v.chose_a) {
        hit1[v.worker] += t;
      } else {
        hit2[v.worker] += 1.0 - t;
      }
    }
    for (int w = 0; w < num_workers; ++w) {
      WorkerConfusion& c = res.workers[w];
      if (o.two_coin) {
        c.p_first = clamp_p((hit1[w] + a0) / (n1[w] + a0 + b0 + 1e-300));
        c.p_second = clamp_p((hit2[w] + a0) / (n2[w] + a0 + b0 + 1e-300));
      } else {
        c.p_first = c.p_second =
            clamp_p((hit1[w] + hit2[w] + a0) / (n1[w] + n2[w] + a0 + b0 + 1e-300));
      }
      if (c.votes == 0) c.p_first = c.p_second = 0.5;
    }
    double sum_q = 0;
    int voted = 0;
    for (int i = 0; i < num_items; ++i) {
      if (count[i] > 0) {
        sum_q += q[i];
        ++voted;
      }
    }
    res.prior_a = clamp_p(voted > 0 ? (sum_q + 1) / (voted + 2) : 0.5);
    // E-step: log P(votes | canonical A closer) - log P(votes | canonical C closer).
    std::fill(log_odds.begin(), log_odds.end(), std::log(res.prior_a / (1 - res.prior_a)));
    for (const BinaryVote& v : votes) {
      const WorkerConfusion& c = res.workers[v.worker];
      // If canonical A is closer, the closer face is in panel A unless swapped.
      const double p_if_a = v.swapped ? c.p_second : c.p_first;  // P(correct | A closer)
      const double p_if_c = v.swapped ? c.p_first : c.p_second;  // P(correct | C closer)
      const bool chose_canonical_a = v.chose_a != v.swapped;
      log_odds[v.item] += chose_canonical_a ? std::log(p_if_a) - std::log(1 - p_if_c)
                                            : std::log(1 - p_if_a) - std::log(p_if_c);
    }
    double change = 0;
    for (int i = 0; i < num_items; ++i) {
      const double next = count[i] > 0 ? 1.0 / (1.0 + std::exp(-log_odds[i])) : 0.5;
      change = std::max(change, std::abs(next - q[i]));
      q[i] = next;
    }
    if (change <= o.tolerance) {
      res.converged = true;
      break;
    }
  }
  res.iterations = std::min(res.iterations, o.max_iterations);
  return res;
}

}  // namespace blendmetric
