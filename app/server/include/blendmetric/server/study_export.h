// Turning the server's database into the experiment's files: responses.csv (the
// format of responses.h, ready for `aggregate`, `learn` and `experiment`) for triplet
// studies, and categorisation answers with their majority clusters (id,cluster, for
// `experiment --clusters`) for categorisation studies. Used by the researcher view and
// by `blendmetric study export`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/experiment/responses.h"
#include "blendmetric/server/study_store.h"
#include "blendmetric/study/study_plan.h"

namespace blendmetric::server {

// The plan's HITs followed by those composed while the study ran (adaptive mode).
std::vector<Hit> all_hits(const StudyPlan& plan, const StudyStore& store);
Hit hit_from_json(const std::string& id, const std::string& questions_json, int items);
std::string hit_questions_json(const Hit& hit);

// The answers of completed HITs, and the qualification answers of the workers who
// completed one, as responses rows (qualification first per worker, then HITs in the
// order they were started). Abandoned and screened-out HITs are left out.
std::vector<Response> export_responses(const StudyPlan& plan, const StudyStore& store);

struct CategorisationAnswer {
  std::string worker, hit, face, choice;
  int question = 0;
  double rt_ms = 0;
};
std::vector<CategorisationAnswer> export_categorisation(const StudyPlan& plan,
                                                        const StudyStore& store);
// categorisation.csv: worker,hit,question,face,choice,rt_ms
std::string categorisation_csv(const std::vector<CategorisationAnswer>& answers);
// id,cluster,votes: the most chosen seed per face (ties: first seed in plan order).
std::string clusters_csv(const StudyPlan& plan, const std::vector<CategorisationAnswer>& answers);

std::string responses_csv(const std::vector<Response>& rows);

}  // namespace blendmetric::server
