#include "blendmetric/server/study_export.h"

#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "blendmetric/io/csv.h"

namespace blendmetric::server {

std::string hit_questions_json(const Hit& hit) {
  nlohmann::json qs = nlohmann::json::array();
  for (const HitQuestion& q : hit.questions)
    qs.push_back({q.triplet, q.swapped ? 1 : 0, q.control ? q.repeats : -1});
  return qs.dump();
}

Hit hit_from_json(const std::string& id, const std::string& text, int items) {
  Hit h;
  h.id = id;
  const nlohmann::json qs = nlohmann::json::parse(text);
  for (const auto& q : qs) {
    HitQuestion hq;
    hq.triplet = q.at(0).get<int>();
    if (hq.triplet < 0 || hq.triplet >= items)
      throw std::runtime_error("composed HIT " + id + ": item out of range");
    hq.swapped = q.at(1).get<int>() != 0;
    hq.repeats = q.at(2).get<int>();
    hq.control = hq.repeats >= 0;
    h.questions.push_back(hq);
  }
  return h;
}

std::vector<Hit> all_hits(const StudyPlan& plan, const StudyStore& store) {
  std::vector<Hit> hits = plan.hits.hits;
  for (const auto& [index, id, questions] : store.hits()) {
    if (index != static_cast<int>(hits.size()))
      throw std::runtime_error("composed HITs are not contiguous");
    hits.push_back(hit_from_json(id, questions, plan.items()));
  }
  return hits;
}

std::vector<Response> export_responses(const StudyPlan& plan, const StudyStore& store) {
  const std::vector<Hit> hits = all_hits(plan, store);
  std::map<std::string, AssignmentRow> by_id;
  std::set<std::string> finished_workers;
  for (const AssignmentRow& a : store.assignments()) {
    by_id[a.id] = a;
    if (a.status == AssignmentStatus::kComplete) finished_workers.insert(a.worker);
  }
  std::vector<Response> qual, votes;
  std::set<std::pair<std::string, int>> qual_seen;
  for (const AnswerRow& r : store.all_answers()) {
    const AssignmentRow& a = by_id.at(r.assignment);
    if (!finished_workers.count(a.worker) || r.choice.size() != 1) continue;
    const char choice = r.choice[0];
    if (r.qualification) {
      if (r.question < 1 || r.question > static_cast<int>(plan.qualification.size())) continue;
      if (!qual_seen.insert({a.worker, r.question}).second) continue;
      qual.push_back(qualification_response(plan, r.question - 1, a.worker, choice, r.rt_ms));
    } else if (a.status == AssignmentStatus::kComplete) {
      const Hit& hit = hits.at(static_cast<size_t>(a.hit));
      if (r.question < 1 || r.question > static_cast<int>(hit.questions.size())) continue;
      Response row = hit_response(plan, hit, r.question - 1, a.worker, choice, r.rt_ms);
      votes.push_back(std::move(row));
    }
  }
  qual.insert(qual.end(), votes.begin(), votes.end());
  return qual;
}

std::vector<CategorisationAnswer> export_categorisation(const StudyPlan& plan,
                                                        const StudyStore& store) {
  const std::vector<Hit> hits = all_hits(plan, store);
  std::map<std::string, AssignmentRow> by_id;
  for (const AssignmentRow& a : store.assignments()) by_id[a.id] = a;
  std::vector<CategorisationAnswer> out;
  for (const AnswerRow& r : store.all_answers()) {
    const AssignmentRow& a = by_id.at(r.assignment);
    if (a.status != AssignmentStatus::kComplete || r.qualification) continue;
    const Hit& hit = hits.at(static_cast<size_t>(a.hit));
    if (r.question < 1 || r.question > static_cast<int>(hit.questions.size())) continue;
    const int face = plan.faces.at(
        static_cast<size_t>(hit.questions[static_cast<size_t>(r.question - 1)].triplet));
    out.push_back({a.worker, hit.id, plan.expression_ids[static_cast<size_t>(face)], r.choice,
                   r.question, r.rt_ms});
  }
  return out;
}

namespace {
std::string number(double v) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}
}  // namespace

std::string categorisation_csv(const std::vector<CategorisationAnswer>& answers) {
  std::ostringstream o;
  o << "worker,hit,question,face,choice,rt_ms\n";
  for (const auto& a : answers) {
    o << csv_escape(a.worker) << ',' << csv_escape(a.hit) << ',' << a.question << ','
      << csv_escape(a.face) << ',' << csv_escape(a.choice) << ',' << number(a.rt_ms) << '\n';
  }
  return o.str();
}

std::string clusters_csv(const StudyPlan& plan, const std::vector<CategorisationAnswer>& answers) {
  std::map<std::string, std::map<std::string, int>> votes;
  for (const auto& a : answers) ++votes[a.face][a.choice];
  std::ostringstream o;
  o << "id,cluster,votes\n";
  for (int f : plan.faces) {
    const std::string& id = plan.expression_ids[static_cast<size_t>(f)];
    auto it = votes.find(id);
    if (it == votes.end()) continue;
    std::string best;
    int best_n = -1, total = 0;
    for (const std::string& s : plan.seed_names) {
      const auto v = it->second.find(s);
      const int n = v == it->second.end() ? 0 : v->second;
      total += n;
      if (n > best_n) best_n = n, best = s;
    }
    o << csv_escape(id) << ',' << csv_escape(best) << ',' << total << '\n';
  }
  return o.str();
}

std::string responses_csv(const std::vector<Response>& rows) {
  std::ostringstream o;
  write_responses(o, rows);
  return o.str();
}

}  // namespace blendmetric::server
