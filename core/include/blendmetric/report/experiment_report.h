// The experiment report (`blendmetric experiment`): index.html, its figures and its
// tables, written from the results of the experiment's stages (evaluation/
// experiment_stages.h). Above `evaluation` in the layering: it presents what the
// stages computed and computes nothing itself.
#pragma once

#include <filesystem>

#include "blendmetric/evaluation/experiment_stages.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric {

// Writes into the folder `dir`, each file atomically:
//   index.html                      the page (Table 1, Table 2, weights, heat maps,
//                                   clustering, quality report), opening without a server
//   table1.{csv,svg}, table1_heldout_expressions.{csv,svg}   Table 1 per kind of split
//   table2.csv                      Pearson and Spearman of the distance matrices
//   weights.{csv,svg}               every learned weight; the ten largest groups as bars
//   heatmap_{euclidean,parametric,perceptual}.svg
//   mds_<metric>.svg, clustering.csv  when results.clustering has experimental clusters
// `rig` and `seed` are described on the page; results.faces (if any) are shown as
// thumbnails.
void write_experiment_report(const std::filesystem::path& dir, const Rig& rig, unsigned long seed,
                             const ExperimentResults& results);

}  // namespace blendmetric
