// The HIT design of paper section 3.4: HITs of 12 questions, two of which are control
// questions repeating an earlier question of the same HIT with A and C swapped; every
// triplet judged by at least K (20) workers, none of whom sees a triplet twice; and a
// qualification test of items with known answers. Everything is seeded
// (std::mt19937_64 with an explicit seed) and bit-for-bit deterministic.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/experiment/triplets.h"

namespace blendmetric {

struct HitDesignOptions {
  int questions_per_hit = 12;  // shown questions, controls included
  int controls_per_hit = 2;    // repeats of earlier questions with A and C swapped
  int votes_per_triplet = 20;  // K: distinct workers per HIT, so votes per triplet
  int min_control_gap = 2;     // a control comes at least this many positions after its original
  std::uint64_t seed = 1;
};

struct HitQuestion {
  int triplet = 0;       // index into the triplet list
  bool swapped = false;  // shown with A and C exchanged relative to the triplet list
  bool control = false;  // a repeat of question `repeats`, with `swapped` flipped
  int repeats = -1;      // for a control: 0-based position in the HIT of its original
};

struct Hit {
  std::string id;  // "h0001", ...
  std::vector<HitQuestion> questions;
};

struct HitPlan {
  std::vector<Hit> hits;
  int votes_per_triplet = 0;  // every HIT is to be done by this many distinct workers
};

// Splits triplets into HITs. The triplets are shuffled and cut into groups of
// questions_per_hit - controls_per_hit original questions; each triplet is an original
// in exactly one HIT, shown in a random orientation. The last group, if short, is
// filled with triplets drawn from one other HIT (each filler then has 2K votes, and
// the two HITs need 2K distinct workers between them). The
// controls repeat distinct originals at random later positions (at least
// min_control_gap after the original), A and C swapped. With every HIT done by K
// distinct workers (assign_workers), every triplet gets at least K votes.
//
// Inputs:
//   num_triplets  number of triplets (indices 0..num_triplets-1), > 0
//   options       see HitDesignOptions
// Outputs:
//   the plan, HITs in order h0001, h0002, ...
// Throws InputError when the options are inconsistent (e.g. no original questions,
// more controls than originals, a gap that does not fit, fewer triplets than one HIT
// needs when fillers would repeat a triplet inside a HIT).
HitPlan plan_hits(int num_triplets, const HitDesignOptions& options);

// One HIT of the given original questions (triplet indices, distinct, exactly
// questions_per_hit - controls_per_hit of them) in the given order, each shown in a
// random orientation, with controls placed as plan_hits places them. Used for HITs
// composed while a study runs (adaptive mode). Throws InputError on a wrong count.
Hit compose_hit(const std::vector<int>& originals, const HitDesignOptions& options,
                std::uint64_t seed);

struct HitAssignment {
  int hit = 0;     // index into plan.hits
  int worker = 0;  // index into the worker pool
};

// Gives every HIT plan.votes_per_triplet distinct workers, drawn with probability
// proportional to each worker's activity (heavy-tailed activities give the usual crowd
// with a few very active workers), such that no worker is given two HITs that share a
// triplet: no worker sees a triplet twice, except a control's deliberate repeat.
//
// Inputs:
//   plan      from plan_hits
//   activity  one positive relative rate per worker in the pool
//   seed      for the draws
// Outputs:
//   assignments, grouped by HIT in plan order
// HITs sharing triplets (a filler HIT and its source) are staffed first. A pool of K
// workers suffices when the triplets fill the HITs exactly, 2K otherwise.
// Throws InputError when the pool is too small for K distinct eligible workers.
std::vector<HitAssignment> assign_workers(const HitPlan& plan, const std::vector<double>& activity,
                                          std::uint64_t seed);

// hit_plan.csv for deployment: `hit,question,triplet,ref,a,c,control,repeats` with
// question numbers from 1, expression ids as shown, control 0/1 and the question number
// a control repeats (empty otherwise). Written atomically.
void write_hit_plan(const std::filesystem::path& path, const HitPlan& plan,
                    const ExpressionSet& expressions, const std::vector<Triplet>& triplets,
                    const std::vector<std::string>& triplet_ids);

struct QualificationItem {
  std::string id;             // "qual01", ...
  int ref = 0, a = 0, c = 0;  // expression indices, a and c as shown
  char answer = 'a';          // the shown panel much closer to ref
  double ratio = 0;           // d(ref, closer) / d(ref, farther)

  int closer() const { return answer == 'a' ? a : c; }
};

struct QualificationOptions {
  int items = 5;           // length of the test
  double max_ratio = 0.4;  // easy: d(ref, closer) <= max_ratio * d(ref, farther)
  std::uint64_t seed = 1;
};

// Picks easy triplets with known answers for the qualification test: one candidate is
// much closer to the reference than the other (ratio of distances <= max_ratio, all
// three distances > 0). References are visited in a random order and each gives at
// most one item while enough references remain; the pair is random among the easy
// pairs of that reference, shown in a random orientation.
//
// Inputs:
//   distances  M x M symmetric matrix of distances between expressions (any units,
//              e.g. mean vertex distance or a perceptual model's distance)
//   options    see QualificationOptions
// Outputs:
//   options.items items, ids qual01, qual02, ...
// Throws InputError when the matrix is not square/finite/non-negative or fewer than
// options.items easy triplets exist.
std::vector<QualificationItem> qualification_test(const Eigen::MatrixXd& distances,
                                                  const QualificationOptions& options = {});

// qualification.csv: `item,ref,a,c,answer` with expression ids as shown and answer
// 'a' or 'c'. Written atomically; read back against an expression set, errors naming
// file, line and column (ratio is not stored and reads as 0).
void write_qualification(const std::filesystem::path& path, const ExpressionSet& expressions,
                         const std::vector<QualificationItem>& items);
std::vector<QualificationItem> read_qualification(const std::filesystem::path& path,
                                                  const ExpressionSet& expressions);

}  // namespace blendmetric
