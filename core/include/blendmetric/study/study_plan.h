// plan.json: the fixed design of a crowd study, written by `study create` and read by
// the server, the offline page and `study export`. A triplet study holds the triplet
// list, the HIT plan (hit_design.h: 12 questions with 2 swapped controls, K workers
// per HIT, nobody seeing a triplet twice) and the qualification items with their
// answers; a categorisation study holds the faces to categorise and the seed faces
// (the paper's happy, angry, surprised, sad), with HITs of faces and no controls.
// Every expression has one stimulus image, stimuli/sNNNN.png, named by index so no id
// from a user file ever becomes a path.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/experiment/hit_design.h"
#include "blendmetric/experiment/responses.h"
#include "blendmetric/study/study_config.h"

namespace blendmetric {

struct StudyPlan {
  StudyType type = StudyType::kTriplet;
  std::vector<std::string> expression_ids;
  std::vector<std::string> stimuli;  // file name under stimuli/, one per expression
  // Triplet studies.
  std::vector<Triplet> triplets;  // canonical orientation
  std::vector<std::string> triplet_ids;
  std::vector<QualificationItem> qualification;
  // Categorisation studies: HitQuestion::triplet indexes `faces`.
  std::vector<int> faces;  // expression indices
  std::vector<int> seeds;  // expression indices of the seed faces
  std::vector<std::string> seed_names;
  HitDesignOptions design;
  HitPlan hits;

  int items() const {  // what HitQuestion::triplet counts: triplets or faces
    return static_cast<int>(type == StudyType::kTriplet ? triplets.size() : faces.size());
  }
};

// A triplet study over `expression_ids`: plan_hits(triplets, design).
StudyPlan make_triplet_plan(const std::vector<std::string>& expression_ids,
                            const std::vector<Triplet>& triplets,
                            const std::vector<std::string>& triplet_ids,
                            const std::vector<QualificationItem>& qualification,
                            const HitDesignOptions& design);
// A categorisation study: each face (expression index) judged by design.votes_per_triplet
// workers, design.questions_per_hit faces per HIT, no controls; `seeds` are expression
// indices shown as the choices, named by `seed_names`.
StudyPlan make_categorisation_plan(const std::vector<std::string>& expression_ids,
                                   const std::vector<int>& faces, const std::vector<int>& seeds,
                                   const std::vector<std::string>& seed_names,
                                   HitDesignOptions design);

void write_study_plan(const std::filesystem::path& path, const StudyPlan& plan);
// Reads plan.json defensively: every index in range, HITs consistent with the design,
// controls repeating earlier questions. Errors name the file and the field.
StudyPlan read_study_plan(const std::filesystem::path& path);
StudyPlan parse_study_plan(const std::string& json_text, const std::string& source);

// A HIT as the web page shows it (JSON): id, questions with question numbers from 1,
// expression ids as shown and image paths relative to the page's folder
// ("../stimuli/..."); triplets also carry triplet ids and control flags.
std::string hit_json(const StudyPlan& plan, const Hit& hit);
// The qualification items for the page; answers only when `with_answers` (the offline
// page checks them itself; the server keeps them).
std::string qualification_json(const StudyPlan& plan, bool with_answers);

// The responses.csv row of an answer to question `question` (0-based) of `hit`, `choice`
// 'a' or 'c' as shown (triplet studies).
Response hit_response(const StudyPlan& plan, const Hit& hit, int question,
                      const std::string& worker, char choice, double rt_ms);
Response qualification_response(const StudyPlan& plan, int item, const std::string& worker,
                                char choice, double rt_ms);

}  // namespace blendmetric
