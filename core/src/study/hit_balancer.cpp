#include "blendmetric/study/hit_balancer.h"

#include <algorithm>
#include <stdexcept>

namespace blendmetric {

HitBalancer::HitBalancer(const std::vector<Hit>& hits, int items) : num_items_(items) {
  for (const Hit& h : hits) add_hit(h);
}

int HitBalancer::add_hit(const Hit& hit) {
  std::vector<int> its;
  for (const HitQuestion& q : hit.questions) {
    if (q.triplet < 0 || q.triplet >= num_items_)
      throw std::out_of_range("HitBalancer: item out of range");
    its.push_back(q.triplet);
  }
  std::sort(its.begin(), its.end());
  its.erase(std::unique(its.begin(), its.end()), its.end());
  items_.push_back(std::move(its));
  active_.push_back(0);
  complete_.push_back(0);
  return static_cast<int>(items_.size()) - 1;
}

std::optional<int> HitBalancer::choose(const std::string& worker, int target) const {
  const std::vector<char>* s = seen(worker);
  std::optional<int> best;
  for (size_t h = 0; h < items_.size(); ++h) {
    const int staffed = active_[h] + complete_[h];
    if (staffed >= target) continue;
    if (best) {
      const size_t b = static_cast<size_t>(*best);
      const int best_staffed = active_[b] + complete_[b];
      if (staffed > best_staffed || (staffed == best_staffed && complete_[h] >= complete_[b]))
        continue;
    }
    if (s) {
      bool clash = false;
      for (int it : items_[h]) clash = clash || (*s)[static_cast<size_t>(it)];
      if (clash) continue;
    }
    best = static_cast<int>(h);
  }
  return best;
}

void HitBalancer::assigned(int hit, const std::string& worker) {
  ++active_.at(static_cast<size_t>(hit));
  auto& s = seen_[worker];
  if (s.empty()) s.assign(static_cast<size_t>(num_items_), 0);
  for (int it : items_[static_cast<size_t>(hit)]) s[static_cast<size_t>(it)] = 1;
}

void HitBalancer::completed(int hit) {
  --active_.at(static_cast<size_t>(hit));
  ++complete_.at(static_cast<size_t>(hit));
}

void HitBalancer::released(int hit) { --active_.at(static_cast<size_t>(hit)); }

void HitBalancer::withdrawn(int hit, const std::string& worker) {
  released(hit);
  auto it = seen_.find(worker);
  if (it == seen_.end()) return;
  // A worker's HITs never share an item (choose() refuses a clash), so these items were
  // seen through this HIT alone.
  for (int item : items_[static_cast<size_t>(hit)]) it->second[static_cast<size_t>(item)] = 0;
  if (std::none_of(it->second.begin(), it->second.end(), [](char c) { return c != 0; }))
    seen_.erase(it);
}

bool HitBalancer::has_seen(const std::string& worker, int item) const {
  const std::vector<char>* s = seen(worker);
  return s && (*s)[static_cast<size_t>(item)];
}

const std::vector<char>* HitBalancer::seen(const std::string& worker) const {
  auto it = seen_.find(worker);
  return it == seen_.end() ? nullptr : &it->second;
}

}  // namespace blendmetric
