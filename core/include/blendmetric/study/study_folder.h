// `blendmetric study create`: a study folder a researcher can serve, open from disk
// in a lab, edit and export from.
//
//   STUDY/study.json        texts, completion and server settings (the researcher edits)
//   STUDY/plan.json         the fixed design (study_plan.h)
//   STUDY/expressions.csv, triplets.csv, hit_plan.csv, qualification.csv   the design as CSV
//   STUDY/features.csv      the 55 features per expression (for adaptive mode)
//   STUDY/stimuli/sNNNN.png one image per expression, from the renderer
//   STUDY/web/              the built web page, plus study-data.js for the offline page
//
// The folder is assembled under a temporary name and renamed into place: a failed run
// leaves nothing behind.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "blendmetric/experiment/hit_design.h"
#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/run/run_control.h"
#include "blendmetric/study/study_plan.h"

namespace blendmetric {

// Renders `expressions` of `rig` (one row of weights each) to `dir / file_names[i]`,
// every face framed identically. The app supplies it (core has no OpenGL).
using StimulusRenderer = std::function<void(const Rig& rig, const ExpressionSet& expressions,
                                            const std::vector<std::string>& file_names,
                                            const std::filesystem::path& dir)>;

struct StudyCreateOptions {
  StudyType type = StudyType::kTriplet;
  HitDesignOptions design;             // 12 questions, 2 controls, K = 20 by default
  QualificationOptions qualification;  // 5 easy items by Euclidean distance
  std::vector<std::string> seeds = {"happy", "angry", "surprised", "sad"};  // categorisation
  int faces_per_hit = 14;                                                   // categorisation
  FeatureOptions features;
  bool features_csv = true;
  std::filesystem::path web_dir;  // the built page (index.html and its files)
};

struct StudyCreateSummary {
  int expressions = 0, stimuli = 0, items = 0, hits = 0, workers_per_hit = 0,
      qualification_items = 0;
  long questions_to_answer = 0;  // hits x workers x questions
};

// Inputs: the rig and expressions, the triplets (triplet studies; ignored for
// categorisation) with their ids, options, the renderer, the output folder (must not
// exist, or be empty). Throws InputError on bad input, and Cancelled when control.cancel
// is set (between stages); nothing is written then.
StudyCreateSummary create_study(const Rig& rig, const ExpressionSet& expressions,
                                const std::vector<Triplet>& triplets,
                                const std::vector<std::string>& triplet_ids,
                                const StudyCreateOptions& options, const StimulusRenderer& render,
                                const std::filesystem::path& out_dir,
                                const RunControl& control = {});

// web/study-data.js for the page opened from disk: the public texts, every HIT and the
// qualification items with answers (the offline page checks them itself). The server
// never serves this file.
std::string offline_study_data_js(const StudyConfig& config, const StudyPlan& plan);

}  // namespace blendmetric
