// Options and helpers shared by the blendmetric subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/rig/expression_set.h"
#include "blendmetric/rig/rig.h"
#include "blendmetric/rig/weight_list.h"  // parse_weights, used by most commands

namespace blendmetric::cli {

// The optional RIG positional (a rig folder, its rig.json, an ICT-FaceKit folder, or
// "sample-face", the default) and --derive PRESET.
struct RigArgs {
  std::string rig = "sample-face";
  std::string derive;
  std::string mesh;                      // glTF: the main mesh
  std::string identity;                  // ICT-FaceKit: identity coefficients "c0,c1,..."
  std::vector<std::string> positionals;  // [RIG] FILE... when files follow the rig
};
// Adds [RIG], --derive, --mesh and --identity. `files` are required positionals after the optional
// RIG (e.g. expressions.csv): given one value fewer than rig + files, the RIG is left out.
void add_rig_args(CLI::App& cmd, RigArgs& args,
                  const std::vector<std::pair<std::string*, std::string>>& files = {});
Rig load_rig_args(const RigArgs& args);
// The arguments of the rig at `path`, nothing else set (a rig named by an option).
RigArgs rig_at(const std::string& path);

// read_expression_set, with its notes (a capture take's unmapped columns) on stderr.
ExpressionSet read_expressions(const std::filesystem::path& path, const Rig& rig);

// Feature-extraction options (landmark rule, normalisation, curvature radius).
struct FeatureArgs {
  int landmark_count = 0;
  double landmark_threshold = 0;
  double landmark_share = 382.0 / 2126.0;
  std::string landmarks_file;
  bool per_model = false;
  double radius_factor = CurvatureOptions{}.radius_factor;
};
void add_feature_args(CLI::App& cmd, FeatureArgs& args);
// A CLI11 check: the value is a finite number > 0 (NaN, infinities and signs refused).
CLI::Validator positive_finite();
// Options for `rig`; an explicit --landmarks file is stored into rig.landmarks.
FeatureOptions feature_options(const FeatureArgs& args, Rig& rig);

// "simulated observers" when the quality report `aggregate` wrote beside the labels
// (<labels>.quality.json) says every worker was a simulated observer, else "". A report
// that cannot be read is noted on stderr and changes nothing: it is provenance, not an
// input.
std::string observers_named_by_report(const std::string& labels);

// `path` with its extension replaced by `suffix`: beside("out/r.csv", ".quality.json")
// is "out/r.quality.json" (files written next to a main output).
std::filesystem::path beside(const std::string& path, const std::string& suffix);

// How messages name an output: main() sends -o /dev/stdout to a duplicate /dev/fd/N of
// the standard output (set_shown_output records it); shown_output gives the name the
// user wrote for such a path, any other path as it is.
void set_shown_output(const std::string& path, const std::string& shown);
std::string shown_output(const std::string& path);

// A side output written beside the main output `output` (a matrix's SVG, a quality
// report, ...): `side`, or nothing when `output` is a stream (-o /dev/stdout, a FIFO, a
// device), which has no folder to put it in; then one line on stderr says that `what`
// was not written.
std::optional<std::filesystem::path> side_output(const std::string& output,
                                                 const std::filesystem::path& side,
                                                 const std::string& what);

// What a command reads: files, and folders whose whole contents it depends on (a rig
// folder — its rig.json's folder —, a study folder).
struct CommandInputs {
  std::vector<std::filesystem::path> files;
  std::vector<std::filesystem::path> folders;
};
// The folder a rig argument reads (its folder, or a rig.json's folder); none for
// "sample-face".
void add_rig_input(CommandInputs& inputs, const RigArgs& rig);

// --euclidean-floor A: the weight added to the whole-face modes of a learned region-aware
// metric (use_region_learning); checked >= 0.
void add_euclidean_floor_option(CLI::App& cmd, double& floor);
// --without A,...: attributes (disp_x ... saliency) whose five statistics the learned
// metric may not weigh (parse_attribute_list reads it).
void add_without_option(CLI::App& cmd, std::string& attributes);
// Refuses, before anything is written, an output that resolves (symlinks and ".."
// included) to one of the inputs or into one of the input folders: InputError naming the
// output and the input, so the input is never destroyed. Empty paths are ignored.
void refuse_outputs_over_inputs(const CommandInputs& inputs,
                                const std::vector<std::filesystem::path>& outputs);

// The subcommands; each registers itself on `app`.
void register_rig_commands(CLI::App& app);         // sample-face, info, blend
void register_feature_commands(CLI::App& app);     // features, curvature, saliency
void register_experiment_commands(CLI::App& app);  // grid, select, triplets
void register_metric_commands(CLI::App& app);      // learn, distance, matrix
void register_crowd_commands(CLI::App& app);       // simulate, aggregate
void register_study_commands(CLI::App& app);       // evaluate, experiment
void register_collection_commands(CLI::App& app);  // study create/export, serve, simulate-study
void register_assistant_commands(CLI::App& app);   // fit, prune
void register_render_commands(CLI::App& app);      // render, stimuli

// Renders the experiment report's face thumbnails (ExperimentOptions::thumbnails).
std::vector<std::string> report_thumbnails(const Rig& rig, const ExpressionSet& set,
                                           const std::filesystem::path& dir);

}  // namespace blendmetric::cli
