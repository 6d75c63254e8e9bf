#include "blendmetric/study/study_folder.h"

#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "blendmetric/experiment/simulated_observers.h"
#include "blendmetric/features/feature_table.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/rig/expression_set.h"

namespace blendmetric {
namespace fs = std::filesystem;
using nlohmann::json;

std::string offline_study_data_js(const StudyConfig& c, const StudyPlan& plan) {
  json hits = json::array();
  for (const Hit& h : plan.hits.hits) hits.push_back(json::parse(hit_json(plan, h)));
  const json data{{"type", to_string(c.type)},
                  {"title", c.title},
                  {"consent", c.consent},
                  {"instructions", c.instructions},
                  {"payment_note", c.payment_note},
                  {"completion_message", c.completion.message},
                  {"hits", hits},
                  {"qualification", json::parse(qualification_json(plan, true))}};
  // JSON is valid JavaScript; "</" is escaped so the text cannot close a script tag.
  std::string text = data.dump();
  std::string safe;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      safe += "<\\/";
      ++i;
    } else {
      safe += text[i];
    }
  }
  return "// Written by `blendmetric study create` for the page opened from disk (lab mode).\n"
         "window.BLENDMETRIC_STUDY = " +
         safe + ";\n";
}

StudyCreateSummary create_study(const Rig& rig, const ExpressionSet& e,
                                const std::vector<Triplet>& triplets,
                                const std::vector<std::string>& triplet_ids,
                                const StudyCreateOptions& o, const StimulusRenderer& render,
                                const fs::path& out, const RunControl& control) {
  // A cancel between stages or stimuli abandons the folder (write_folder_atomically).
  auto report = [&](const std::string& stage, double f) {
    if (control.cancelled()) throw Cancelled("study create");
    control.report(stage, f);
  };
  std::error_code ec;
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec))) {
    throw InputError(out.string() + ": the study folder exists and is not empty");
  }
  if (o.web_dir.empty() || !fs::is_regular_file(o.web_dir / "index.html", ec)) {
    throw InputError("study create: the web page is not built (no index.html in '" +
                     o.web_dir.string() +
                     "'): build the project with Node.js and npm present, or pass --web-dir");
  }
  if (e.size() < 3) throw InputError("study create: at least three expressions are needed");

  // Expressions shown: the set, plus the seed faces of a categorisation study.
  ExpressionSet shown = e;
  StudyPlan plan;
  if (o.type == StudyType::kTriplet) {
    if (triplets.empty()) throw InputError("study create: no triplets");
    QualificationOptions q = o.qualification;
    q.seed = o.design.seed;
    const auto qual = qualification_test(euclidean_distance_matrix(rig, e.weights), q);
    plan = make_triplet_plan(e.ids, triplets, triplet_ids, qual, o.design);
  } else {
    const Eigen::MatrixXd seeds = seed_faces(rig.target_names, o.seeds);
    std::vector<int> faces(static_cast<size_t>(e.size())), seed_rows;
    for (int i = 0; i < e.size(); ++i) faces[static_cast<size_t>(i)] = i;
    shown.weights.conservativeResize(e.size() + seeds.rows(), Eigen::NoChange);
    for (Eigen::Index s = 0; s < seeds.rows(); ++s) {
      std::string id = "seed-" + o.seeds[static_cast<size_t>(s)];
      while (shown.index_of(id) >= 0) id += "_";
      shown.ids.push_back(id);
      shown.weights.row(e.size() + s) = seeds.row(s);
      seed_rows.push_back(static_cast<int>(e.size() + s));
    }
    if (shown.extra.cols() > 0) shown.extra.conservativeResize(shown.size(), Eigen::NoChange);
    // A seed face has no value in the set's data columns (an emotion's weights, say):
    // unknown, written as an empty cell, not 0.
    if (shown.extra.cols() > 0)
      shown.extra.bottomRows(seeds.rows()).setConstant(std::numeric_limits<double>::quiet_NaN());
    if (!shown.text_names.empty())
      shown.text.resize(static_cast<size_t>(shown.size()),
                        std::vector<std::string>(shown.text_names.size()));
    HitDesignOptions d = o.design;
    d.questions_per_hit = o.faces_per_hit;
    plan = make_categorisation_plan(shown.ids, faces, seed_rows, o.seeds, d);
  }

  // Assemble beside the target, then rename.
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  fs::create_directories(parent, ec);
  std::random_device device;
  const fs::path tmp =
      parent / (out.filename().string() + ".tmp-" + std::to_string(device() % 1000000));
  struct Cleanup {
    fs::path p;
    bool keep = false;
    ~Cleanup() {
      std::error_code ec2;
      if (!keep) fs::remove_all(p, ec2);
    }
  } cleanup{tmp};
  fs::create_directories(tmp / "stimuli");
  fs::create_directories(tmp / "web");

  const StudyConfig config = default_study_config(o.type, o.design.seed);
  write_study_config(tmp / "study.json", config);
  write_study_plan(tmp / "plan.json", plan);
  write_expression_set(tmp / "expressions.csv", rig, shown);
  if (o.type == StudyType::kTriplet) {
    write_triplets(tmp / "triplets.csv", e, triplets);
    write_hit_plan(tmp / "hit_plan.csv", plan.hits, e, triplets, triplet_ids);
    write_qualification(tmp / "qualification.csv", e, plan.qualification);
  }
  if (o.features_csv) {
    FeatureExtractor fx(rig, o.features);
    FeatureTable t{shown.ids, feature_names(), Eigen::MatrixXd(shown.size(), kNumFeatures)};
    for (int i = 0; i < shown.size(); ++i) {
      t.values.row(i) = fx.compute(shown.weights.row(i).transpose()).transpose();
      report("features", static_cast<double>(i + 1) / shown.size());
    }
    write_feature_table(tmp / "features.csv", "id", t);
  }
  report("stimuli", 0);
  render(rig, shown, plan.stimuli, tmp / "stimuli");
  for (const std::string& name : plan.stimuli) {
    if (!fs::is_regular_file(tmp / "stimuli" / name, ec)) {
      throw InputError("study create: the renderer wrote no " + name);
    }
  }
  report("stimuli", 1);
  for (const auto& entry : fs::directory_iterator(o.web_dir)) {
    if (entry.is_regular_file()) fs::copy_file(entry.path(), tmp / "web" / entry.path().filename());
  }
  write_file_atomically(tmp / "web" / "study-data.js",
                        [&](std::ostream& s) { s << offline_study_data_js(config, plan); });

  if (fs::exists(out, ec)) fs::remove(out, ec);  // empty, checked above
  fs::rename(tmp, out, ec);
  if (ec)
    throw InputError(out.string() + ": cannot move the study folder into place: " + ec.message());
  cleanup.keep = true;

  StudyCreateSummary s;
  s.expressions = shown.size();
  s.stimuli = static_cast<int>(plan.stimuli.size());
  s.items = plan.items();
  s.hits = static_cast<int>(plan.hits.hits.size());
  s.workers_per_hit = plan.hits.votes_per_triplet;
  s.qualification_items = static_cast<int>(plan.qualification.size());
  s.questions_to_answer =
      static_cast<long>(s.hits) * s.workers_per_hit * plan.design.questions_per_hit;
  return s;
}

}  // namespace blendmetric
