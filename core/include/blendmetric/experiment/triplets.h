// Query triplets of paper section 3.4: a reference B and two candidates A and C.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/rig/expression_set.h"

namespace blendmetric {

struct Triplet {
  int ref = 0, a = 0, c = 0;  // row indices into an expression set
};

// Every (reference, {A, C}) with A < C, both different from the reference —
// M * C(M-1, 2) for M expressions (9,828 for 28) — without those in which any of the
// three pairs is closer than `min_distance` in mean vertex distance (unit-box units;
// the paper's imperceptibility threshold 0.001). Ordered by reference, then A, then C.
std::vector<Triplet> all_triplets(const Rig& rig, const ExpressionSet& expressions,
                                  double min_distance);

// triplets.csv: `triplet,ref,a,c` with expression ids; triplet ids "q0001"...
void write_triplets(const std::filesystem::path& path, const ExpressionSet& expressions,
                    const std::vector<Triplet>& triplets);
// Reads triplets.csv; each id must name an expression of `expressions` and the three
// must differ. Errors name file, line and column.
std::vector<Triplet> read_triplets(const std::filesystem::path& path,
                                   const ExpressionSet& expressions,
                                   std::vector<std::string>* triplet_ids = nullptr);

}  // namespace blendmetric
