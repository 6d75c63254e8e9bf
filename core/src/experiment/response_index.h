// Integer indices over response rows, built while checking their structure (see
// check_responses); shared by the reader and the aggregation. Private to the
// experiment sources. The string views point into the rows, which must outlive it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "blendmetric/experiment/responses.h"

namespace blendmetric::detail {

struct ResponseIndex {
  std::vector<std::string_view> worker_ids;   // sorted
  std::vector<std::string_view> triplet_ids;  // in order of first appearance
  std::vector<int> worker;                    // per row: index into worker_ids
  std::vector<int> triplet;                   // per row: index into triplet_ids
  std::vector<int> submission;                // per row: index of its (worker, hit) pair
  std::vector<int> original;                  // per row: for a control, the row it repeats; else -1
  int submissions = 0;
};

// Checks the rows as check_responses documents and indexes them. Throws InputError.
ResponseIndex index_responses(const std::vector<Response>& responses, const std::string& source,
                              const std::vector<long>* line_numbers);

}  // namespace blendmetric::detail
