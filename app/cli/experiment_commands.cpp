// grid, select, triplets: the expression sets and query triplets of paper 3.3-3.4.
#include <cstdio>
#include <iostream>
#include <memory>

#include "blendmetric/experiment/expression_grid.h"
#include "blendmetric/experiment/triplets.h"
#include "blendmetric/io/input_error.h"
#include "cli_common.h"

namespace blendmetric::cli {

void register_experiment_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand(
        "grid", "Every weight vector on a uniform grid that satisfies the rig's constraint");
    auto rig_args = std::make_shared<RigArgs>();
    auto step = std::make_shared<double>(0.1);
    auto out = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args);
    cmd->add_option("--step", *step, "Grid step; 1 must be a whole multiple of it (default 0.1)");
    cmd->add_option("-o,--output", *out, "Output expressions CSV: id,<target names>")->required();
    cmd->callback([=] {
      const Rig rig = load_rig_args(*rig_args);
      const ExpressionSet grid = expression_grid(rig, *step);
      write_expression_set(*out, rig, grid);
      std::cout << grid.size() << " weight vectors (" << to_string(rig.constraint) << ", step "
                << *step << ") written to " << *out << "\n";
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "select", "Pick expressions uniformly along their Euclidean distance to the neutral");
    auto rig_args = std::make_shared<RigArgs>();
    auto from = std::make_shared<std::string>();
    auto count = std::make_shared<int>(28);
    auto out = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args);
    cmd->add_option("--from", *from, "Candidate expressions CSV (e.g. from `grid`)")->required();
    cmd->add_option("--count", *count, "How many to select (default 28, as in the paper)");
    cmd->add_option("-o,--output", *out, "Output expressions CSV")->required();
    cmd->callback([=] {
      const Rig rig = load_rig_args(*rig_args);
      const ExpressionSet candidates = read_expressions(*from, rig);
      std::vector<double> d;
      const ExpressionSet chosen = select_uniform_by_distance(rig, candidates, *count, &d);
      write_expression_set(*out, rig, chosen);
      std::printf(
          "selected %d of %d expressions, distance to neutral %.4g .. %.4g; written to %s\n",
          chosen.size(), candidates.size(), d.front(), d.back(), out->c_str());
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "triplets", "All (reference, A, C) query triplets without imperceptible pairs");
    auto rig_args = std::make_shared<RigArgs>();
    auto expressions = std::make_shared<std::string>();
    auto min_distance = std::make_shared<double>(0.001);
    auto out = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args, {{expressions.get(), "expressions.csv"}});
    cmd->add_option("--min-distance", *min_distance,
                    "Drop triplets with a pair closer than this mean vertex distance (unit-box "
                    "units; default 0.001)");
    cmd->add_option("-o,--output", *out, "Output CSV: triplet,ref,a,c")->required();
    cmd->callback([=] {
      if (!(*min_distance >= 0)) throw InputError("--min-distance: must be >= 0");
      const Rig rig = load_rig_args(*rig_args);
      const ExpressionSet e = read_expressions(*expressions, rig);
      const auto all = all_triplets(rig, e, 0.0);
      const auto kept = all_triplets(rig, e, *min_distance);
      write_triplets(*out, e, kept);
      std::cout << kept.size() << " of " << all.size() << " triplets kept (min distance "
                << *min_distance << "); written to " << *out << "\n";
    });
  }
}

}  // namespace blendmetric::cli
