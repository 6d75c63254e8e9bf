#include "cli_common.h"

#include <cstdio>
#include <fstream>
#include <map>

#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/io/resolved_path.h"
#include "blendmetric/rig/derived_targets.h"
#include "blendmetric/rig/gltf_rig.h"
#include "blendmetric/rig/rig_io.h"

namespace blendmetric::cli {

void add_rig_args(CLI::App& cmd, RigArgs& args,
                  const std::vector<std::pair<std::string*, std::string>>& files) {
  const char* rig_help =
      "Rig folder, its rig.json, an ICT-FaceKit folder, a .gltf/.glb file, or 'sample-face' "
      "(default)";
  if (files.empty()) {
    cmd.add_option("rig", args.rig, rig_help);
  } else {
    std::string names = "[RIG]", help = std::string("[RIG] ") + rig_help;
    for (const auto& f : files) {
      names += " " + f.second;
      help += "; then " + f.second;
    }
    const int n = static_cast<int>(files.size());
    cmd.add_option("positionals", args.positionals, help)
        ->expected(n, n + 1)
        ->required()
        ->type_name(names);
    cmd.parse_complete_callback([&args, files] {
      size_t k = 0;
      if (args.positionals.size() > files.size()) args.rig = args.positionals[k++];
      for (const auto& f : files) *f.first = args.positionals[k++];
    });
  }
  cmd.add_option("--derive", args.derive,
                 "Replace the targets by derived targets: a preset file or a shipped preset "
                 "name (facs-emotions)");
  cmd.add_option("--mesh", args.mesh,
                 "glTF: the mesh to use as the face when the file has several with morph "
                 "targets (default: the one with the most; `info` lists them)");
  cmd.add_option("--identity", args.identity,
                 "ICT-FaceKit: another person, the coefficients c0,c1,... of its identity modes "
                 "(identity000.obj, ...; c ~ N(0,1) is a plausible face)");
}

Rig load_rig_args(const RigArgs& args) {
  RigLoadOptions options;
  options.mesh = args.mesh;
  if (!args.identity.empty()) options.identity = parse_number_list(args.identity, "--identity");
  Rig rig = load_rig(args.rig, options);
  if (!args.derive.empty()) rig = derive_targets(rig, load_derived_preset(args.derive));
  return rig;
}

RigArgs rig_at(const std::string& path) {
  RigArgs args;
  args.rig = path;
  return args;
}

ExpressionSet read_expressions(const std::filesystem::path& path, const Rig& rig) {
  ExpressionSet set = read_expression_set(path, rig);
  for (const auto& note : set.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  return set;
}

CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& v) {
        double x;
        return parse_finite_double(v, x) && x > 0 ? std::string() : "must be a finite number > 0";
      },
      "X > 0");
}

void add_feature_args(CLI::App& cmd, FeatureArgs& args) {
  cmd.add_option("--landmark-count", args.landmark_count,
                 "Use the K most varying vertices as landmarks")
      ->check(CLI::Range(1, 100000000));
  cmd.add_option("--landmark-threshold", args.landmark_threshold,
                 "Use vertices whose displacement variance (unit-box units^2) exceeds T")
      ->check(positive_finite());
  cmd.add_option(
      "--landmark-share", args.landmark_share,
      "Share of feature-region vertices used as landmarks (default 0.18, the paper's 382/2126)");
  cmd.add_option(
      "--landmarks", args.landmarks_file,
      "File with explicit landmark vertex indices (0-based, whitespace or comma separated)");
  cmd.add_flag("--per-model-normalization", args.per_model,
               "Normalise each expression by its own bounding box (the paper's literal rule)");
  cmd.add_option("--curvature-radius", args.radius_factor,
                 "Curvature ball radius in mean edge lengths (default 2.3)");
}

FeatureOptions feature_options(const FeatureArgs& args, Rig& rig) {
  FeatureOptions o;
  o.landmarks.count = args.landmark_count;
  o.landmarks.threshold = args.landmark_threshold;
  o.landmarks.share = args.landmark_share;
  o.per_model_normalization = args.per_model;
  o.curvature_radius_factor = args.radius_factor;
  if (!(args.radius_factor > 0)) throw InputError("--curvature-radius: must be positive");
  if (!(args.landmark_share > 0 && args.landmark_share <= 1)) {
    throw InputError("--landmark-share: must be in (0, 1]");
  }
  if (!args.landmarks_file.empty()) {
    std::ifstream in(args.landmarks_file);
    if (!in) throw InputError(args.landmarks_file, 0, "cannot open file");
    std::vector<int> ids;
    long line = 1;
    char ch;
    std::string cur;
    auto flush = [&]() {
      if (cur.empty()) return;
      double v;
      if (!parse_finite_double(cur, v) || v < 0 || v >= rig.num_vertices() ||
          v != static_cast<int>(v)) {
        throw InputError(
            args.landmarks_file, line,
            "'" + cur + "' is not a vertex index below " + std::to_string(rig.num_vertices()));
      }
      ids.push_back(static_cast<int>(v));
      cur.clear();
    };
    while (in.get(ch)) {
      if (ch == ',' || ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r') {
        flush();
        if (ch == '\n') ++line;
      } else {
        cur += ch;
      }
    }
    flush();
    if (ids.empty()) throw InputError(args.landmarks_file, 0, "no landmark indices");
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    rig.landmarks = ids;
  }
  return o;
}

namespace {

bool within(const std::filesystem::path& path, const std::filesystem::path& folder) {
  const std::filesystem::path rel = path.lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::string observers_named_by_report(const std::string& labels) {
  const std::filesystem::path report = beside(labels, ".quality.json");
  if (!std::filesystem::exists(report)) return "";
  try {
    const ReportedWorkers r = reported_workers(read_file(report), report.string());
    if (r.workers > 0 && r.simulated == r.workers) return "simulated observers";
  } catch (const InputError& e) {
    std::fprintf(stderr, "note: %s; the observers stay unknown\n", e.what());
  }
  return "";
}

void add_rig_input(CommandInputs& inputs, const RigArgs& rig) {
  const std::filesystem::path p = rig.rig;
  // A rig that does not exist is reported by loading it.
  if (rig.rig.empty() || rig.rig == "sample-face" || !std::filesystem::exists(p)) return;
  // A glTF file is one file (outputs beside it are fine); a rig.json is its whole folder.
  // Any other file (an expressions CSV given where the rig goes) is one file too, so that
  // loading it says what a rig is rather than its folder being refused as an output.
  if (!std::filesystem::is_directory(p) && (is_gltf_file(p) || p.extension() != ".json")) {
    inputs.files.push_back(p);
    return;
  }
  inputs.folders.push_back(std::filesystem::is_directory(p) ? p
                           : p.parent_path().empty()        ? "."
                                                            : p.parent_path());
}

void refuse_outputs_over_inputs(const CommandInputs& inputs,
                                const std::vector<std::filesystem::path>& outputs) {
  for (const std::filesystem::path& out : outputs) {
    if (out.empty()) continue;
    const std::filesystem::path o = resolved_path(out);
    for (const std::filesystem::path& in : inputs.files) {
      if (!in.empty() && resolved_path(in) == o) {
        throw InputError(
            out.string(), 0,
            "is an input of this command (" + in.string() + "); choose another output");
      }
    }
    for (const std::filesystem::path& folder : inputs.folders) {
      if (!folder.empty() && within(o, resolved_path(folder))) {
        throw InputError(out.string(), 0,
                         "lies in the folder " + folder.string() +
                             ", an input of this command; choose an output outside it");
      }
    }
  }
}

std::filesystem::path beside(const std::string& path, const std::string& suffix) {
  std::filesystem::path p = path;
  return p.parent_path() / (p.stem().string() + suffix);
}

namespace {
std::map<std::string, std::string>& shown_outputs() {
  static std::map<std::string, std::string> names;
  return names;
}
}  // namespace

void set_shown_output(const std::string& path, const std::string& shown) {
  shown_outputs()[path] = shown;
}

std::string shown_output(const std::string& path) {
  const auto it = shown_outputs().find(path);
  return it == shown_outputs().end() ? path : it->second;
}

std::optional<std::filesystem::path> side_output(const std::string& output,
                                                 const std::filesystem::path& side,
                                                 const std::string& what) {
  if (!is_stream_target(output)) return side;
  std::fprintf(stderr,
               "blendmetric: %s not written: the output %s is a stream; give -o FILE for it\n",
               what.c_str(), shown_output(output).c_str());
  return std::nullopt;
}

void add_euclidean_floor_option(CLI::App& cmd, double& floor) {
  cmd.add_option("--euclidean-floor", floor,
                 "Weight added to the whole-face modes (region.face.shape.*) after learning a "
                 "region-aware metric: a Euclidean term under the learned ones that the labels "
                 "cannot prune (default 0)")
      ->check(CLI::NonNegativeNumber);
}

void add_without_option(CLI::App& cmd, std::string& attributes) {
  cmd.add_option("--without", attributes,
                 "Attributes whose statistics get no weight, comma-separated (disp_x ... k_gauss, "
                 "saliency; e.g. saliency, three quarters of the feature time on ICT-FaceKit)");
}

}  // namespace blendmetric::cli
