#include "blendmetric/experiment/response_triplets.h"

#include <unordered_map>

namespace blendmetric {

ResponseTriplets triplets_from_responses(const std::vector<Response>& responses) {
  ResponseTriplets out;
  std::unordered_map<std::string, int> expression_index, triplet_index;
  auto expression = [&](const std::string& id) {
    auto [it, fresh] = expression_index.emplace(id, static_cast<int>(out.expressions.ids.size()));
    if (fresh) out.expressions.ids.push_back(id);
    return it->second;
  };
  for (const Response& r : responses) {
    if (r.qualification) continue;
    const int ref = expression(r.ref), a = expression(r.a), c = expression(r.c);
    if (triplet_index.emplace(r.triplet, static_cast<int>(out.triplets.size())).second) {
      out.triplets.push_back({ref, a, c});
      out.triplet_ids.push_back(r.triplet);
    }
  }
  return out;
}

}  // namespace blendmetric
