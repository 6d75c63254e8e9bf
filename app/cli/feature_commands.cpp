// features, curvature, saliency.
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/features/feature_ranges_io.h"
#include "blendmetric/features/feature_table.h"
#include "blendmetric/features/surface_fields.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/expression_set.h"
#include "cli_common.h"
#include "progress.h"

namespace blendmetric::cli {
namespace {

// Features of every row, one extractor per thread (up to the cores), or one extractor
// using the cores for a single expression's work when there are few rows.
Eigen::MatrixXd compute_all(const Rig& rig, const FeatureOptions& opt,
                            const Eigen::MatrixXd& weights) {
  const Eigen::Index m = weights.rows();
  Eigen::MatrixXd out(m, opt.region_features ? kNumAllFeatures : kNumFeatures);
  const unsigned threads = static_cast<unsigned>(
      std::min<Eigen::Index>(hardware_threads(), std::max<Eigen::Index>(1, m / 4)));
  Progress progress("features", static_cast<long>(m));
  std::atomic<long> done{0};
  // Few expressions: one extractor, its work split over the cores instead.
  FeatureOptions each = opt;
  if (threads == 1) each.threads = hardware_threads();
  auto work = [&](unsigned t) {
    FeatureExtractor fx(rig, each);
    for (Eigen::Index i = t; i < m; i += threads) {
      out.row(i) = fx.compute(weights.row(i).transpose()).transpose();
      const long d = ++done;
      if (t == 0) progress.step(d);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  progress.step(static_cast<long>(m));
  return out;
}

void write_table(const std::string& path, const std::vector<std::string>& header,
                 const std::vector<std::string>& ids, const Eigen::MatrixXd& values) {
  write_feature_table(path, header[0],
                      FeatureTable{ids, {header.begin() + 1, header.end()}, values});
}

// A short table of a few telling features, for a terminal (first 12 expressions).
void print_summary(const std::vector<std::string>& ids, const Eigen::MatrixXd& values) {
  const char* shown[] = {"disp_y.mean", "disp_z.var", "normal_z.mean",
                         "k_mean.mean", "k_min.skew", "saliency.mean"};
  std::vector<int> cols;
  for (const char* name : shown) {
    cols.push_back(static_cast<int>(
        std::find(feature_names().begin(), feature_names().end(), name) - feature_names().begin()));
  }
  size_t width = 10;
  for (const auto& id : ids) width = std::max(width, id.size() + 2);
  std::printf("%-*s", static_cast<int>(width), "id");
  for (const char* name : shown) std::printf("%15s", name);
  std::printf("\n");
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(values.rows(), 12); ++i) {
    std::printf("%-*s", static_cast<int>(width), ids[static_cast<size_t>(i)].c_str());
    for (int c : cols) std::printf("%15.5g", values(i, c));
    std::printf("\n");
  }
  if (values.rows() > 12) std::printf("... %ld more\n", static_cast<long>(values.rows() - 12));
  std::fflush(stdout);
}

std::vector<std::string> vertex_ids(Eigen::Index n) {
  std::vector<std::string> ids(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) ids[static_cast<size_t>(i)] = std::to_string(i);
  return ids;
}

// Fields of a raw mesh with the default ball (radius_factor mean edge lengths) and the
// paper's saliency epsilon.
const SurfaceFields& analyze(const Mesh& mesh, SurfaceAnalyzer& analyzer, double radius_factor,
                             bool with_saliency) {
  SurfaceFieldOptions opt;
  opt.curvature.radius = 0;
  opt.curvature.radius_factor = radius_factor;
  opt.compute_saliency = with_saliency;
  return analyzer.compute(mesh.vertices, opt);
}

}  // namespace

void register_feature_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand("features",
                                   "Compute the paper's 55 features per expression (section 3.5)");
    auto rig_args = std::make_shared<RigArgs>();
    auto feat = std::make_shared<FeatureArgs>();
    auto weights = std::make_shared<std::string>();
    auto expressions = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto normalize = std::make_shared<bool>(false);
    auto ranges_out = std::make_shared<std::string>();
    auto feature_set = std::make_shared<std::string>("paper");
    add_rig_args(*cmd, *rig_args);
    add_feature_args(*cmd, *feat);
    auto* w = cmd->add_option("--weights", *weights,
                              std::string("One expression's weights: ") + kWeightsSyntax);
    auto* e =
        cmd->add_option("--expressions", *expressions, "Expression set CSV: id,<target names>");
    w->excludes(e);
    cmd->add_flag("--normalize", *normalize,
                  "Min-max normalise each feature to [0,1] over the expressions");
    cmd->add_option("--ranges-out", *ranges_out, "With --normalize: save the ranges as JSON");
    cmd->add_option(
           "--feature-set", *feature_set,
           "paper (the 55 of section 3.5, the default) or regions (those and the region features)")
        ->check(CLI::IsMember({"paper", "regions"}));
    cmd->add_option("-o,--output", *out, "Output CSV: id,<feature names>")->required();
    cmd->callback([=] {
      CommandInputs in{{*expressions, feat->landmarks_file}, {}};
      add_rig_input(in, *rig_args);
      refuse_outputs_over_inputs(in, {*out, *ranges_out});
      Rig rig = load_rig_args(*rig_args);
      FeatureOptions opt = feature_options(*feat, rig);
      opt.region_features = *feature_set == "regions";
      const std::vector<std::string>& names = feature_names(opt);
      ExpressionSet set;
      if (!expressions->empty()) {
        set = read_expressions(*expressions, rig);
      } else if (!weights->empty()) {
        set.ids = {"expression"};
        set.weights = parse_weights(*weights, rig, "--weights").transpose();
      } else {
        throw InputError("features: give --weights or --expressions");
      }
      Eigen::MatrixXd values = compute_all(rig, opt, set.weights);
      if (*normalize) {
        const FeatureRanges ranges = fit_ranges(values, names);
        apply_ranges(ranges, values);
        if (!ranges_out->empty()) save_feature_ranges(ranges, *ranges_out);
      }
      std::vector<std::string> header{"id"};
      header.insert(header.end(), names.begin(), names.end());
      write_table(*out, header, set.ids, values);
      print_summary(set.ids, values);
      std::cout << "wrote " << shown_output(*out) << ": " << set.size() << " expressions x "
                << names.size() << " features\n";
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "curvature", "Per-vertex normal-cycle principal curvatures of a mesh (Eq. 2)");
    auto mesh_path = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto radius = std::make_shared<double>(CurvatureOptions{}.radius_factor);
    cmd->add_option("mesh", *mesh_path, "Mesh file (OBJ; PLY/OFF/STL through OpenMesh)")
        ->required();
    cmd->add_option("--radius", *radius, "Ball radius in mean edge lengths (default 2.3)");
    cmd->add_option("-o,--output", *out, "Output CSV: vertex,k_min,k_max,mean,gaussian")
        ->required();
    cmd->callback([=] {
      if (!(*radius > 0)) throw InputError("--radius: must be positive");
      const Mesh mesh = read_mesh(*mesh_path);
      SurfaceAnalyzer analyzer(mesh.triangles, mesh.num_vertices());
      const SurfaceFields& f = analyze(mesh, analyzer, *radius, false);
      Eigen::MatrixXd v(mesh.num_vertices(), 4);
      v << f.curvature.k_min, f.curvature.k_max, f.k_mean, f.k_gauss;
      write_table(*out, {"vertex", "k_min", "k_max", "mean", "gaussian"}, vertex_ids(v.rows()), v);
      std::cout << "wrote " << shown_output(*out) << ": " << v.rows() << " vertices\n";
    });
  }
  {
    auto* cmd = app.add_subcommand("saliency", "Per-vertex mesh saliency (Lee et al. 2005, Eq. 3)");
    auto mesh_path = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto radius = std::make_shared<double>(CurvatureOptions{}.radius_factor);
    cmd->add_option("mesh", *mesh_path, "Mesh file (OBJ; PLY/OFF/STL through OpenMesh)")
        ->required();
    cmd->add_option("--curvature-radius", *radius,
                    "Curvature ball radius in mean edge lengths (default 2.3)");
    cmd->add_option("-o,--output", *out, "Output CSV: vertex,saliency")->required();
    cmd->callback([=] {
      if (!(*radius > 0)) throw InputError("--curvature-radius: must be positive");
      const Mesh mesh = read_mesh(*mesh_path);
      SurfaceAnalyzer analyzer(mesh.triangles, mesh.num_vertices());
      const SurfaceFields& f = analyze(mesh, analyzer, *radius, true);
      write_table(*out, {"vertex", "saliency"}, vertex_ids(mesh.num_vertices()), f.saliency);
      std::cout << "wrote " << shown_output(*out) << ": " << mesh.num_vertices() << " vertices\n";
    });
  }
}

}  // namespace blendmetric::cli
