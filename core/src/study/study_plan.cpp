#include "blendmetric/study/study_plan.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "../io/json_fields.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"

namespace blendmetric {
namespace {

using nlohmann::json;

const char* const kFormat = "blendmetric-study-plan";

std::vector<std::string> stimulus_names(size_t n) {
  std::vector<std::string> out;
  char name[32];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(name, sizeof name, "s%04zu.png", i + 1);
    out.push_back(name);
  }
  return out;
}

std::string image(const StudyPlan& p, int expression) {
  return "../stimuli/" + p.stimuli.at(static_cast<size_t>(expression));
}

}  // namespace

StudyPlan make_triplet_plan(const std::vector<std::string>& ids,
                            const std::vector<Triplet>& triplets,
                            const std::vector<std::string>& triplet_ids,
                            const std::vector<QualificationItem>& qualification,
                            const HitDesignOptions& design) {
  if (triplet_ids.size() != triplets.size())
    throw InputError("study plan: one id per triplet expected");
  StudyPlan p;
  p.type = StudyType::kTriplet;
  p.expression_ids = ids;
  p.stimuli = stimulus_names(ids.size());
  p.triplets = triplets;
  p.triplet_ids = triplet_ids;
  p.qualification = qualification;
  p.design = design;
  p.hits = plan_hits(static_cast<int>(triplets.size()), design);
  return p;
}

StudyPlan make_categorisation_plan(const std::vector<std::string>& ids,
                                   const std::vector<int>& faces, const std::vector<int>& seeds,
                                   const std::vector<std::string>& seed_names,
                                   HitDesignOptions design) {
  if (seeds.size() < 2)
    throw InputError("categorisation study: at least two seed faces are needed");
  if (seed_names.size() != seeds.size())
    throw InputError("categorisation study: one name per seed expected");
  if (faces.empty()) throw InputError("categorisation study: no faces to categorise");
  StudyPlan p;
  p.type = StudyType::kCategorisation;
  p.expression_ids = ids;
  p.stimuli = stimulus_names(ids.size());
  p.faces = faces;
  p.seeds = seeds;
  p.seed_names = seed_names;
  design.controls_per_hit = 0;
  design.questions_per_hit =
      std::min<int>(design.questions_per_hit, static_cast<int>(faces.size()));
  p.design = design;
  p.hits = plan_hits(static_cast<int>(faces.size()), design);
  return p;
}

void write_study_plan(const std::filesystem::path& path, const StudyPlan& p) {
  json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["type"] = to_string(p.type);
  j["expressions"] = p.expression_ids;
  j["stimuli"] = p.stimuli;
  j["design"] = {{"questions_per_hit", p.design.questions_per_hit},
                 {"controls_per_hit", p.design.controls_per_hit},
                 {"votes_per_triplet", p.design.votes_per_triplet},
                 {"min_control_gap", p.design.min_control_gap},
                 {"seed", p.design.seed}};
  json ts = json::array();
  for (size_t t = 0; t < p.triplets.size(); ++t) {
    ts.push_back({p.triplet_ids[t], p.triplets[t].ref, p.triplets[t].a, p.triplets[t].c});
  }
  j["triplets"] = ts;
  json qs = json::array();
  for (const QualificationItem& q : p.qualification) {
    qs.push_back({q.id, q.ref, q.a, q.c, std::string(1, q.answer)});
  }
  j["qualification"] = qs;
  j["faces"] = p.faces;
  j["seeds"] = p.seeds;
  j["seed_names"] = p.seed_names;
  j["votes_per_hit"] = p.hits.votes_per_triplet;
  json hs = json::array();
  for (const Hit& h : p.hits.hits) {
    json qv = json::array();
    for (const HitQuestion& q : h.questions)
      qv.push_back({q.triplet, q.swapped ? 1 : 0, q.control ? q.repeats : -1});
    hs.push_back({{"id", h.id}, {"questions", qv}});
  }
  j["hits"] = hs;
  write_file_atomically(path, [&](std::ostream& o) { o << j.dump() << '\n'; });
}

StudyPlan parse_study_plan(const std::string& text, const std::string& source) {
  auto bad = [&](const std::string& field, const std::string& what) {
    detail::fail_field(source, field, what);
  };
  const json j = detail::parse_json(text, source);
  StudyPlan p;
  try {
    if (!j.is_object() || j.value("format", "") != kFormat)
      bad("format", std::string("must be \"") + kFormat + "\"");
    if (j.at("version").get<int>() != 1) bad("version", "must be 1");
    const std::string type = j.at("type").get<std::string>();
    if (type == "triplet") {
      p.type = StudyType::kTriplet;
    } else if (type == "categorisation") {
      p.type = StudyType::kCategorisation;
    } else {
      bad("type", "must be \"triplet\" or \"categorisation\"");
    }
    p.expression_ids = j.at("expressions").get<std::vector<std::string>>();
    p.stimuli = j.at("stimuli").get<std::vector<std::string>>();
    const int m = static_cast<int>(p.expression_ids.size());
    if (m < 3) bad("expressions", "at least three expressions are needed");
    if (p.stimuli != stimulus_names(p.expression_ids.size()))
      bad("stimuli", "must be s0001.png, s0002.png, ...");
    if (std::set<std::string>(p.expression_ids.begin(), p.expression_ids.end()).size() !=
        p.expression_ids.size()) {
      bad("expressions", "ids must be unique");
    }
    auto expression = [&](const json& v, const char* field) {
      const int i = v.get<int>();
      if (i < 0 || i >= m) bad(field, "expression index " + std::to_string(i) + " out of range");
      return i;
    };
    const json& d = j.at("design");
    p.design.questions_per_hit = d.at("questions_per_hit").get<int>();
    p.design.controls_per_hit = d.at("controls_per_hit").get<int>();
    p.design.votes_per_triplet = d.at("votes_per_triplet").get<int>();
    p.design.min_control_gap = d.at("min_control_gap").get<int>();
    p.design.seed = d.at("seed").get<std::uint64_t>();
    for (const json& t : j.at("triplets")) {
      if (!t.is_array() || t.size() != 4) bad("triplets", "each must be [id, ref, a, c]");
      p.triplet_ids.push_back(t[0].get<std::string>());
      Triplet tr{expression(t[1], "triplets"), expression(t[2], "triplets"),
                 expression(t[3], "triplets")};
      if (tr.ref == tr.a || tr.ref == tr.c || tr.a == tr.c)
        bad("triplets", "a triplet needs three expressions");
      p.triplets.push_back(tr);
    }
    for (const json& q : j.at("qualification")) {
      if (!q.is_array() || q.size() != 5)
        bad("qualification", "each must be [id, ref, a, c, answer]");
      QualificationItem it;
      it.id = q[0].get<std::string>();
      it.ref = expression(q[1], "qualification");
      it.a = expression(q[2], "qualification");
      it.c = expression(q[3], "qualification");
      const std::string ans = q[4].get<std::string>();
      if (ans != "a" && ans != "c") bad("qualification", "answer must be \"a\" or \"c\"");
      it.answer = ans[0];
      p.qualification.push_back(it);
    }
    for (const json& f : j.at("faces")) p.faces.push_back(expression(f, "faces"));
    for (const json& s : j.at("seeds")) p.seeds.push_back(expression(s, "seeds"));
    p.seed_names = j.at("seed_names").get<std::vector<std::string>>();
    if (p.seed_names.size() != p.seeds.size()) bad("seed_names", "one name per seed expected");
    if (p.type == StudyType::kTriplet && p.triplets.empty()) bad("triplets", "no triplets");
    if (p.type == StudyType::kCategorisation && (p.faces.empty() || p.seeds.size() < 2)) {
      bad("faces", "a categorisation study needs faces and at least two seeds");
    }
    p.hits.votes_per_triplet = j.at("votes_per_hit").get<int>();
    if (p.hits.votes_per_triplet < 1) bad("votes_per_hit", "must be at least 1");
    std::set<std::string> hit_ids;
    const int items = p.items();
    for (const json& h : j.at("hits")) {
      Hit hit;
      hit.id = h.at("id").get<std::string>();
      if (hit.id.empty() || !hit_ids.insert(hit.id).second)
        bad("hits", "HIT ids must be unique and non-empty");
      for (const json& q : h.at("questions")) {
        if (!q.is_array() || q.size() != 3)
          bad("hits", "each question must be [item, swapped, repeats]");
        HitQuestion hq;
        hq.triplet = q[0].get<int>();
        if (hq.triplet < 0 || hq.triplet >= items)
          bad("hits", "HIT " + hit.id + ": item out of range");
        hq.swapped = q[1].get<int>() != 0;
        hq.repeats = q[2].get<int>();
        hq.control = hq.repeats >= 0;
        if (hq.control) {
          const int pos = static_cast<int>(hit.questions.size());
          if (hq.repeats >= pos || hit.questions[hq.repeats].control ||
              hit.questions[hq.repeats].triplet != hq.triplet ||
              hit.questions[hq.repeats].swapped == hq.swapped) {
            bad("hits", "HIT " + hit.id +
                            ": a control must repeat an earlier question with A and C swapped");
          }
        }
        hit.questions.push_back(hq);
      }
      if (hit.questions.empty() || hit.questions.size() > 1000)
        bad("hits", "HIT " + hit.id + ": 1 to 1000 questions");
      p.hits.hits.push_back(std::move(hit));
    }
    if (p.hits.hits.empty()) bad("hits", "no HITs");
  } catch (const json::exception& e) {
    throw InputError(source + ": malformed plan (" + std::string(e.what()) + ")");
  }
  return p;
}

StudyPlan read_study_plan(const std::filesystem::path& path) {
  return parse_study_plan(read_file(path), path.string());
}

std::string hit_json(const StudyPlan& p, const Hit& hit) {
  json qs = json::array();
  for (size_t i = 0; i < hit.questions.size(); ++i) {
    const HitQuestion& q = hit.questions[i];
    json o;
    o["question"] = i + 1;
    if (p.type == StudyType::kTriplet) {
      const Triplet& t = p.triplets.at(static_cast<size_t>(q.triplet));
      const int a = q.swapped ? t.c : t.a, c = q.swapped ? t.a : t.c;
      o["kind"] = "triplet";
      o["triplet"] = p.triplet_ids[static_cast<size_t>(q.triplet)];
      o["ref"] = p.expression_ids[t.ref];
      o["a"] = p.expression_ids[a];
      o["c"] = p.expression_ids[c];
      o["ref_image"] = image(p, t.ref);
      o["a_image"] = image(p, a);
      o["c_image"] = image(p, c);
      o["control"] = q.control;
    } else {
      const int f = p.faces.at(static_cast<size_t>(q.triplet));
      o["kind"] = "category";
      o["face"] = p.expression_ids[f];
      o["face_image"] = image(p, f);
      json choices = json::array();
      for (size_t s = 0; s < p.seeds.size(); ++s) {
        choices.push_back({{"id", p.seed_names[s]}, {"image", image(p, p.seeds[s])}});
      }
      o["choices"] = choices;
    }
    qs.push_back(o);
  }
  return json{{"id", hit.id}, {"questions", qs}}.dump();
}

std::string qualification_json(const StudyPlan& p, bool with_answers) {
  json out = json::array();
  for (size_t i = 0; i < p.qualification.size(); ++i) {
    const QualificationItem& q = p.qualification[i];
    json o{{"question", i + 1},
           {"kind", "triplet"},
           {"item", q.id},
           {"ref", p.expression_ids[q.ref]},
           {"a", p.expression_ids[q.a]},
           {"c", p.expression_ids[q.c]},
           {"ref_image", image(p, q.ref)},
           {"a_image", image(p, q.a)},
           {"c_image", image(p, q.c)}};
    if (with_answers) o["answer"] = std::string(1, q.answer);
    out.push_back(o);
  }
  return out.dump();
}

Response hit_response(const StudyPlan& p, const Hit& hit, int question, const std::string& worker,
                      char choice, double rt_ms) {
  const HitQuestion& q = hit.questions.at(static_cast<size_t>(question));
  const Triplet& t = p.triplets.at(static_cast<size_t>(q.triplet));
  Response r;
  r.worker = worker;
  r.hit = hit.id;
  r.question = question + 1;
  r.triplet = p.triplet_ids[static_cast<size_t>(q.triplet)];
  r.ref = p.expression_ids[t.ref];
  r.a = p.expression_ids[q.swapped ? t.c : t.a];
  r.c = p.expression_ids[q.swapped ? t.a : t.c];
  r.choice = choice;
  r.rt_ms = rt_ms;
  r.control = q.control;
  return r;
}

Response qualification_response(const StudyPlan& p, int item, const std::string& worker,
                                char choice, double rt_ms) {
  const QualificationItem& q = p.qualification.at(static_cast<size_t>(item));
  Response r;
  r.worker = worker;
  r.hit = "qualification";
  r.question = item + 1;
  r.triplet = q.id;
  r.ref = p.expression_ids[q.ref];
  r.a = p.expression_ids[q.a];
  r.c = p.expression_ids[q.c];
  r.choice = choice;
  r.rt_ms = rt_ms;
  r.qualification = true;
  return r;
}

}  // namespace blendmetric
