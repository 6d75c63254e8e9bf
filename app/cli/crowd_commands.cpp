// simulate, aggregate: simulated observers and the crowd quality control (paper 3.4, 4.1).
#include <cstdio>
#include <iostream>
#include <memory>

#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/experiment/response_triplets.h"
#include "blendmetric/experiment/simulated_observers.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"
#include "cli_common.h"

namespace blendmetric::cli {
void register_crowd_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand(
        "simulate",
        "SIMULATED observers answer the triplets (for tests and demos; never human data)");
    auto rig_args = std::make_shared<RigArgs>();
    auto triplets = std::make_shared<std::string>();
    auto expressions = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto opt = std::make_shared<SimulationOptions>();
    add_rig_args(*cmd, *rig_args, {{triplets.get(), "triplets.csv"}});
    cmd->add_option("--expressions", *expressions, "The expressions CSV the triplets name")
        ->required();
    cmd->add_option("--votes", opt->votes_per_triplet, "Votes per triplet (default 20)");
    cmd->add_option("--observers", opt->observers,
                    "Pool of simulated observers (default 173, as in the paper)");
    cmd->add_option("--careless", opt->observer.careless_share,
                    "Share of careless observers (default 0.03)");
    cmd->add_option("--too-fast", opt->observer.too_fast_share,
                    "Share of too-fast observers (default 0.02)");
    cmd->add_option("--seed", opt->seed,
                    "Seed (default 1); the same seed gives the same responses");
    cmd->add_option("-o,--output", *out,
                    "Output responses.csv; the qualification key is written beside it as "
                    "<name>.qualification.csv")
        ->required();
    cmd->callback([=] {
      const Rig rig = load_rig_args(*rig_args);
      const ExpressionSet e = read_expressions(*expressions, rig);
      std::vector<std::string> ids;
      const auto t = read_triplets(*triplets, e, &ids);
      const PerceptionModel model = make_perception_model(rig.target_names);
      QualificationOptions q;
      q.seed = opt->seed;
      const auto qual = qualification_test(model.distances(e.weights), q);
      const SimulatedStudy study = simulate_triplet_study(e, model, t, ids, qual, *opt);
      const auto key =
          side_output(*out, beside(*out, ".qualification.csv"), "the qualification key");
      OutputBatch outputs;  // the responses and their key together or not at all
      if (key) write_qualification(*key, e, qual);
      write_responses(*out, study.responses);
      outputs.commit();
      std::printf("%zu responses of %zu simulated observers to %zu triplets written to %s%s%s%s\n",
                  study.responses.size(), study.observers.size(), t.size(),
                  shown_output(*out).c_str(), key ? " (qualification key " : "",
                  key ? key->c_str() : "", key ? ")" : "");
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "aggregate", "Quality control and majority (or Dawid-Skene) labels per triplet");
    auto responses = std::make_shared<std::string>();
    auto triplets = std::make_shared<std::string>();
    auto expressions = std::make_shared<std::string>();
    auto qualification = std::make_shared<std::string>();
    auto method = std::make_shared<std::string>("majority");
    auto out = std::make_shared<std::string>();
    auto opt = std::make_shared<AggregationOptions>();
    auto no_qual = std::make_shared<bool>(false), no_time = std::make_shared<bool>(false),
         no_controls = std::make_shared<bool>(false), no_drop = std::make_shared<bool>(false);
    cmd->add_option("responses", *responses, "responses.csv")->required();
    cmd->add_option("--triplets", *triplets,
                    "triplets.csv fixing each triplet's A/C orientation (default: first showing)");
    cmd->add_option("--qualification", *qualification,
                    "Qualification key (default: <responses>.qualification.csv when it exists)");
    cmd->add_option("--method", *method, "majority (default) or dawid-skene");
    cmd->add_flag("--no-qualification-rule", *no_qual,
                  "Do not require a fully correct qualification test");
    cmd->add_flag("--no-time-rule", *no_time, "Do not reject HITs faster than the SD of HIT times");
    cmd->add_flag("--no-control-rule", *no_controls,
                  "Do not reject HITs with both controls inconsistent");
    cmd->add_flag("--no-worker-drop", *no_drop, "Do not drop workers with 3 or more rejected HITs");
    cmd->add_option(
           "-o,--output", *out,
           "Output labels.csv: ref,a,c,r,votes_a,votes_c; the quality report goes beside it as "
           "<name>.quality.json")
        ->required();
    cmd->callback([=] {
      refuse_outputs_over_inputs(
          {{*responses, *triplets, *qualification, beside(*responses, ".qualification.csv")}, {}},
          {*out, beside(*out, ".quality.json")});
      AggregationOptions o = *opt;
      o.require_qualification = !*no_qual;
      o.reject_fast_hits = !*no_time;
      o.reject_inconsistent_controls = !*no_controls;
      o.drop_unreliable_workers = !*no_drop;
      if (*method == "dawid-skene") {
        o.method = LabelMethod::kDawidSkene;
      } else if (*method != "majority") {
        throw InputError("--method: must be 'majority' or 'dawid-skene'");
      }
      const auto rows = read_responses(*responses);
      ResponseTriplets rt = triplets_from_responses(rows);
      if (!triplets->empty()) {
        rt.triplet_ids.clear();
        rt.triplets = read_triplets(*triplets, rt.expressions, &rt.triplet_ids);
      }
      std::vector<QualificationItem> key;
      std::string key_path = *qualification;
      if (key_path.empty() && std::filesystem::exists(beside(*responses, ".qualification.csv"))) {
        key_path = beside(*responses, ".qualification.csv").string();
      }
      if (!key_path.empty()) {
        // Qualification items may name expressions that no triplet uses.
        for (const auto& r : rows) {
          for (const std::string* id : {&r.ref, &r.a, &r.c}) {
            if (rt.expressions.index_of(*id) < 0) rt.expressions.ids.push_back(*id);
          }
        }
        key = read_qualification(key_path, rt.expressions);
      }
      const AggregationResult result =
          aggregate_responses(rows, rt.expressions, rt.triplets, rt.triplet_ids, key, o);
      const auto report =
          side_output(*out, beside(*out, ".quality.json"), "the quality report (.quality.json)");
      OutputBatch outputs;  // the labels and their quality report together or not at all
      write_labels(*out, rt.expressions, result.labels);
      if (report) write_quality_report(*report, result.report);
      outputs.commit();
      std::cout << quality_report_text(result.report);
      std::printf("%zu labels written to %s\n", result.labels.size(), shown_output(*out).c_str());
    });
  }
}

}  // namespace blendmetric::cli
