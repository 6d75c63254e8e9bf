#include "blendmetric/studio/judge_session.h"

#include <algorithm>
#include <stdexcept>

namespace blendmetric::studio {

JudgeSession::JudgeSession(const ExpressionSet& set, const std::vector<Triplet>& triplets,
                           const std::vector<std::string>& ids,
                           const std::filesystem::path& responses, std::string worker,
                           std::string hit, unsigned seed)
    : set_(set),
      log_(std::make_unique<ResponseLog>(responses)),
      worker_(std::move(worker)),
      hit_(std::move(hit)) {
  if (ids.size() != triplets.size())
    throw std::invalid_argument("JudgeSession: one id per triplet");
  std::mt19937 rng(seed);
  for (size_t i = 0; i < triplets.size(); ++i) {
    JudgeTrial t{ids[i], triplets[i].ref, triplets[i].a, triplets[i].c};
    if (rng() & 1u) std::swap(t.a, t.c);
    trials_.push_back(t);
  }
  std::shuffle(trials_.begin(), trials_.end(), rng);
}

const JudgeTrial* JudgeSession::current() const {
  return next_ < total() ? &trials_[static_cast<size_t>(next_)] : nullptr;
}

void JudgeSession::answer(char choice, double rt_ms) {
  const JudgeTrial* t = current();
  if (t == nullptr) return;
  if (choice != 'a' && choice != 'c')
    throw std::invalid_argument("JudgeSession: choice is 'a' or 'c'");
  Response r;
  r.worker = worker_;
  r.hit = hit_;
  r.question = next_ + 1;
  r.triplet = t->triplet;
  r.ref = set_.ids[static_cast<size_t>(t->ref)];
  r.a = set_.ids[static_cast<size_t>(t->a)];
  r.c = set_.ids[static_cast<size_t>(t->c)];
  r.choice = choice;
  r.rt_ms = rt_ms;
  log_->append(r);  // durable before the next trial shows
  ++next_;
}

}  // namespace blendmetric::studio
