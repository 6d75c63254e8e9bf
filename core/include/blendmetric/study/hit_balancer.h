// Which HIT an arriving worker gets (the server's assignment policy, kept apart from
// HTTP and SQLite so it can be tested on its own). Every HIT of the plan is to be done
// by `target` distinct workers; a worker is only given a HIT that shares no item
// (triplet or face) with any HIT they were given before, so nobody sees a triplet
// twice (a control's deliberate repeat inside a HIT aside). Among the eligible HITs
// below the target the one with the fewest workers (in progress + done) wins, then
// the one with fewest done, then plan order: the vote counts stay balanced while the
// study runs, not only at its end. An abandoned HIT (released) frees its place.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "blendmetric/experiment/hit_design.h"

namespace blendmetric {

class HitBalancer {
 public:
  // items: the number of triplets (or faces) the HITs' questions index.
  HitBalancer(const std::vector<Hit>& hits, int items);

  // Adds a HIT composed later (adaptive mode); returns its index.
  int add_hit(const Hit& hit);

  // The HIT to give `worker`, or none when every eligible HIT has `target` workers.
  std::optional<int> choose(const std::string& worker, int target) const;

  // Book-keeping, called for every assignment (also when restoring from a database).
  void assigned(int hit, const std::string& worker);  // in progress
  void completed(int hit);                            // in progress -> done
  void released(int hit);                             // in progress -> abandoned / screened out
  // In progress -> as if never assigned (a claim that expired with no answer): the HIT's
  // items are unseen by `worker` again, and a worker left with nothing seen is forgotten,
  // so made-up worker ids leave no state behind.
  void withdrawn(int hit, const std::string& worker);
  size_t workers() const { return seen_.size(); }  // workers with any item seen

  int in_progress(int hit) const { return active_.at(static_cast<size_t>(hit)); }
  int done(int hit) const { return complete_.at(static_cast<size_t>(hit)); }
  int hits() const { return static_cast<int>(items_.size()); }
  // Whether `worker` was ever given a HIT containing `item`.
  bool has_seen(const std::string& worker, int item) const;
  const std::vector<char>* seen(const std::string& worker) const;  // per item, or null

 private:
  std::vector<std::vector<int>> items_;  // distinct items per HIT
  std::vector<int> active_, complete_;
  int num_items_;
  std::unordered_map<std::string, std::vector<char>> seen_;
};

}  // namespace blendmetric
