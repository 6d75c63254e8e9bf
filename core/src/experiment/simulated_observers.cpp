#include "blendmetric/experiment/simulated_observers.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "blendmetric/io/input_error.h"
#include "seeded_random.h"

namespace blendmetric {
namespace {

using detail::SeededRandom;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

void check_observer_options(const ObserverModelOptions& o, const char* what) {
  auto bad = [&](const std::string& m) { throw InputError(std::string(what) + ": " + m); };
  auto share = [&](double x, const char* name) {
    if (!(x >= 0 && x <= 1)) bad(std::string(name) + " must be in [0, 1]");
  };
  share(o.lapse_rate, "lapse_rate");
  share(o.careless_share, "careless_share");
  share(o.too_fast_share, "too_fast_share");
  if (o.careless_share + o.too_fast_share > 1) bad("careless_share + too_fast_share exceeds 1");
  if (!(o.noise_median >= 0) || !(o.noise_log_sd >= 0) || !(o.salience_jitter >= 0)) {
    bad("noise_median, noise_log_sd and salience_jitter must be non-negative");
  }
}

struct RtModel {
  double median_ms = 20000, observer_log_sd = 0.3, activity_log_sd = 1.0;
};

// Draws the pool: kinds by exact counts (round(share * n)) at random places, then each
// observer's noise, salience, response-time median and activity.
std::vector<SimulatedObserver> draw_observers(int n, const ObserverModelOptions& o,
                                              const PerceptionModel& m, const RtModel& rt,
                                              SeededRandom& rng) {
  const int careless = static_cast<int>(std::lround(o.careless_share * n));
  const int fast = std::min(n - careless, static_cast<int>(std::lround(o.too_fast_share * n)));
  std::vector<ObserverKind> kinds(n, ObserverKind::kNormal);
  for (int i = 0; i < careless; ++i) kinds[i] = ObserverKind::kCareless;
  for (int i = careless; i < careless + fast; ++i) kinds[i] = ObserverKind::kTooFast;
  rng.shuffle(kinds);
  std::vector<SimulatedObserver> out(n);
  char id[32];
  for (int i = 0; i < n; ++i) {
    SimulatedObserver& ob = out[i];
    std::snprintf(id, sizeof id, "%s%03d", kSimulatedWorkerPrefix, i + 1);
    ob.id = id;
    ob.kind = kinds[i];
    ob.noise = rng.log_normal(o.noise_median, o.noise_log_sd);
    ob.salience.resize(m.salience.size());
    for (Eigen::Index k = 0; k < m.salience.size(); ++k) {
      ob.salience[k] = rng.log_normal(m.salience[k], o.salience_jitter);
    }
    ob.rt_median_ms = rng.log_normal(rt.median_ms, rt.observer_log_sd);
    ob.activity = rng.log_normal(1.0, rt.activity_log_sd);
  }
  return out;
}

// Noisy perceived distance between two weight vectors, as observer `ob` sees it once.
double noisy_distance(const SimulatedObserver& ob, const PerceptionModel& m,
                      const Eigen::VectorXd& x, const Eigen::VectorXd& y, SeededRandom& rng) {
  const double d = (m.perceive(x, ob.salience) - m.perceive(y, ob.salience)).norm();
  return d * std::exp(ob.noise * rng.normal());
}

char coin(SeededRandom& rng) { return rng.bernoulli(0.5) ? 'a' : 'c'; }

// A normal observer's answer to a showing (ref; a, c).
char judge(const SimulatedObserver& ob, const PerceptionModel& m, double lapse_rate,
           const Eigen::VectorXd& ref, const Eigen::VectorXd& a, const Eigen::VectorXd& c,
           SeededRandom& rng) {
  if (rng.bernoulli(lapse_rate)) return coin(rng);
  const double da = noisy_distance(ob, m, ref, a, rng);
  const double dc = noisy_distance(ob, m, ref, c, rng);
  if (da < dc) return 'a';
  if (dc < da) return 'c';
  return coin(rng);
}

}  // namespace

Eigen::VectorXd PerceptionModel::perceive(const Eigen::VectorXd& w) const {
  return perceive(w, salience);
}

Eigen::VectorXd PerceptionModel::perceive(const Eigen::VectorXd& w,
                                          const Eigen::VectorXd& s) const {
  Eigen::VectorXd p(w.size());
  for (Eigen::Index k = 0; k < w.size(); ++k) p[k] = s[k] * std::pow(std::max(w[k], 0.0), gamma);
  return p;
}

double PerceptionModel::distance(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const {
  return (perceive(x) - perceive(y)).norm();
}

Eigen::MatrixXd PerceptionModel::distances(const Eigen::MatrixXd& weights) const {
  const Eigen::Index m = weights.rows();
  Eigen::MatrixXd p(m, weights.cols());
  for (Eigen::Index i = 0; i < m; ++i) p.row(i) = perceive(weights.row(i).transpose()).transpose();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = i + 1; j < m; ++j) d(i, j) = d(j, i) = (p.row(i) - p.row(j)).norm();
  }
  return d;
}

PerceptionModel make_perception_model(const std::vector<std::string>& names,
                                      const PerceptionOptions& o) {
  if (!(o.gamma > 0) || !std::isfinite(o.gamma))
    throw InputError("perception model: gamma must be > 0");
  if (!(o.default_salience > 0)) throw InputError("perception model: default salience must be > 0");
  std::map<std::string, double> table;
  for (const auto& [name, s] : o.salience) {
    if (!(s > 0) || !std::isfinite(s)) {
      throw InputError("perception model: salience of '" + name + "' must be > 0");
    }
    table[lower(name)] = s;
  }
  PerceptionModel m;
  m.gamma = o.gamma;
  m.salience.resize(static_cast<Eigen::Index>(names.size()));
  for (size_t k = 0; k < names.size(); ++k) {
    const auto it = table.find(lower(names[k]));
    m.salience[static_cast<Eigen::Index>(k)] = it == table.end() ? o.default_salience : it->second;
  }
  return m;
}

char model_choice(const PerceptionModel& m, const Eigen::VectorXd& ref, const Eigen::VectorXd& a,
                  const Eigen::VectorXd& c) {
  const double da = m.distance(ref, a), dc = m.distance(ref, c);
  return da < dc ? 'a' : (dc < da ? 'c' : 0);
}

const char* to_string(ObserverKind kind) {
  switch (kind) {
    case ObserverKind::kNormal:
      return "normal";
    case ObserverKind::kCareless:
      return "careless";
    case ObserverKind::kTooFast:
      return "too-fast";
  }
  return "?";
}

SimulatedStudy simulate_triplet_study(const ExpressionSet& e, const PerceptionModel& m,
                                      const std::vector<Triplet>& triplets,
                                      const std::vector<std::string>& triplet_ids,
                                      const std::vector<QualificationItem>& qualification,
                                      const SimulationOptions& o) {
  check_observer_options(o.observer, "simulated observers");
  if (m.salience.size() != e.weights.cols()) {
    throw InputError("simulated observers: the perception model has " +
                     std::to_string(m.salience.size()) + " targets, the expressions " +
                     std::to_string(e.weights.cols()));
  }
  if (triplet_ids.size() != triplets.size()) {
    throw InputError("simulated observers: one id per triplet expected");
  }
  if (o.observers < 1) throw InputError("simulated observers: the pool is empty");
  if (!(o.control_recall >= 0 && o.control_recall <= 1)) {
    throw InputError("simulated observers: control_recall must be in [0, 1]");
  }
  if (!(o.rt_median_ms > 0 && o.too_fast_rt_median_ms > 0)) {
    throw InputError("simulated observers: response-time medians must be > 0");
  }
  SeededRandom rng(o.seed);
  SimulatedStudy study;
  study.observers = draw_observers(o.observers, o.observer, m,
                                   {o.rt_median_ms, o.rt_observer_log_sd, o.activity_log_sd}, rng);
  HitDesignOptions design;
  design.questions_per_hit = o.questions_per_hit;
  design.controls_per_hit = o.controls_per_hit;
  design.votes_per_triplet = o.votes_per_triplet;
  design.seed = rng.derive(1);
  study.plan = plan_hits(static_cast<int>(triplets.size()), design);
  std::vector<double> activity;
  for (const SimulatedObserver& ob : study.observers) activity.push_back(ob.activity);
  study.assignments = assign_workers(study.plan, activity, rng.derive(2));

  auto w = [&](int i) -> Eigen::VectorXd { return e.weights.row(i).transpose(); };
  auto rt = [&](const SimulatedObserver& ob) {
    return ob.kind == ObserverKind::kTooFast
               ? rng.log_normal(o.too_fast_rt_median_ms, 0.3)
               : rng.log_normal(ob.rt_median_ms, o.rt_question_log_sd);
  };
  std::vector<Response>& out = study.responses;
  out.reserve(study.observers.size() * qualification.size() +
              study.assignments.size() * static_cast<size_t>(o.questions_per_hit));
  for (const SimulatedObserver& ob : study.observers) {
    const bool guess = ob.kind != ObserverKind::kNormal && o.careless_in_qualification;
    for (size_t q = 0; q < qualification.size(); ++q) {
      const QualificationItem& item = qualification[q];
      Response r;
      r.worker = ob.id;
      r.hit = "qualification";
      r.question = static_cast<int>(q) + 1;
      r.triplet = item.id;
      r.ref = e.ids.at(item.ref);
      r.a = e.ids.at(item.a);
      r.c = e.ids.at(item.c);
      r.choice = guess
                     ? coin(rng)
                     : judge(ob, m, o.observer.lapse_rate, w(item.ref), w(item.a), w(item.c), rng);
      r.rt_ms = rt(ob);
      r.qualification = true;
      out.push_back(std::move(r));
    }
  }
  std::vector<int> chosen;  // expression picked at each position of the current HIT
  for (const HitAssignment& as : study.assignments) {
    const SimulatedObserver& ob = study.observers[as.worker];
    const Hit& hit = study.plan.hits[as.hit];
    chosen.assign(hit.questions.size(), -1);
    for (size_t p = 0; p < hit.questions.size(); ++p) {
      const HitQuestion& hq = hit.questions[p];
      const Triplet& t = triplets[hq.triplet];
      const int a = hq.swapped ? t.c : t.a, c = hq.swapped ? t.a : t.c;
      Response r;
      r.worker = ob.id;
      r.hit = hit.id;
      r.question = static_cast<int>(p) + 1;
      r.triplet = triplet_ids[hq.triplet];
      r.ref = e.ids.at(t.ref);
      r.a = e.ids.at(a);
      r.c = e.ids.at(c);
      r.control = hq.control;
      if (ob.kind != ObserverKind::kNormal) {
        r.choice = coin(rng);
      } else if (hq.control && rng.bernoulli(o.control_recall)) {
        r.choice = chosen[hq.repeats] == a ? 'a' : 'c';
      } else {
        r.choice = judge(ob, m, o.observer.lapse_rate, w(t.ref), w(a), w(c), rng);
      }
      chosen[p] = r.choice == 'a' ? a : c;
      r.rt_ms = rt(ob);
      out.push_back(std::move(r));
    }
  }
  return study;
}

struct SimulatedPanel::Random {
  SeededRandom rng;
};

SimulatedPanel::SimulatedPanel(const PerceptionModel& model, int observers,
                               const ObserverModelOptions& options, std::uint64_t seed)
    : model_(model), options_(options), rng_(std::make_unique<Random>(Random{SeededRandom(seed)})) {
  check_observer_options(options, "simulated panel");
  if (observers < 1) throw InputError("simulated panel: the pool is empty");
  observers_ = draw_observers(observers, options, model, {}, rng_->rng);
}

SimulatedPanel::~SimulatedPanel() = default;

char SimulatedPanel::answer(int observer, const Eigen::VectorXd& ref, const Eigen::VectorXd& a,
                            const Eigen::VectorXd& c) {
  const SimulatedObserver& ob = observers_.at(static_cast<size_t>(observer));
  if (ob.kind != ObserverKind::kNormal) return coin(rng_->rng);
  return judge(ob, model_, options_.lapse_rate, ref, a, c, rng_->rng);
}

Eigen::MatrixXd seed_faces(const std::vector<std::string>& target_names,
                           const std::vector<std::string>& seed_names) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(seed_names.size()),
                                            static_cast<Eigen::Index>(target_names.size()));
  for (size_t i = 0; i < seed_names.size(); ++i) {
    int found = -1;
    for (size_t k = 0; k < target_names.size(); ++k) {
      if (lower(target_names[k]) == lower(seed_names[i])) found = static_cast<int>(k);
    }
    if (found < 0)
      throw InputError("categorisation: the rig has no target '" + seed_names[i] + "'");
    s(static_cast<Eigen::Index>(i), found) = 1.0;
  }
  return s;
}

std::vector<int> model_categories(const Eigen::MatrixXd& faces, const Eigen::MatrixXd& seeds,
                                  const PerceptionModel& m) {
  std::vector<int> out(faces.rows(), 0);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    double best = kInf;
    for (Eigen::Index k = 0; k < seeds.rows(); ++k) {
      const double d = m.distance(faces.row(f).transpose(), seeds.row(k).transpose());
      if (d < best) {
        best = d;
        out[f] = static_cast<int>(k);
      }
    }
  }
  return out;
}

CategorisationResult simulate_categorisation(const Eigen::MatrixXd& faces,
                                             const Eigen::MatrixXd& seeds, const PerceptionModel& m,
                                             const CategorisationOptions& o) {
  check_observer_options(o.observer, "simulated categorisation");
  if (seeds.rows() < 1) throw InputError("simulated categorisation: no seed faces");
  if (faces.cols() != m.salience.size() || seeds.cols() != m.salience.size()) {
    throw InputError("simulated categorisation: faces, seeds and model differ in target count");
  }
  if (o.observers < 1) throw InputError("simulated categorisation: no observers");
  SeededRandom rng(o.seed);
  const std::vector<SimulatedObserver> obs = draw_observers(o.observers, o.observer, m, {}, rng);
  const int nf = static_cast<int>(faces.rows()), ns = static_cast<int>(seeds.rows());
  CategorisationResult res;
  res.assignments.resize(o.observers, nf);
  res.votes = Eigen::MatrixXi::Zero(nf, ns);
  for (int i = 0; i < o.observers; ++i) {
    const SimulatedObserver& ob = obs[i];
    res.observer_ids.push_back(ob.id);
    res.observer_kinds.push_back(ob.kind);
    for (int f = 0; f < nf; ++f) {
      int pick = 0;
      if (ob.kind != ObserverKind::kNormal || rng.bernoulli(o.observer.lapse_rate)) {
        pick = rng.index(ns);
      } else {
        double best = kInf;
        for (int k = 0; k < ns; ++k) {
          const double d =
              noisy_distance(ob, m, faces.row(f).transpose(), seeds.row(k).transpose(), rng);
          if (d < best) {
            best = d;
            pick = k;
          }
        }
      }
      res.assignments(i, f) = pick;
      ++res.votes(f, pick);
    }
  }
  res.clusters.assign(nf, 0);
  res.tied.assign(nf, 0);
  for (int f = 0; f < nf; ++f) {
    const int top = res.votes.row(f).maxCoeff();
    std::vector<int> best;
    for (int k = 0; k < ns; ++k) {
      if (res.votes(f, k) == top) best.push_back(k);
    }
    res.clusters[f] = best.front();
    if (best.size() > 1) {
      res.tied[f] = 1;
      // Break the tie by the noiseless model: the tied seed nearest to the face.
      double dbest = kInf;
      for (int k : best) {
        const double d = m.distance(faces.row(f).transpose(), seeds.row(k).transpose());
        if (d < dbest) {
          dbest = d;
          res.clusters[f] = k;
        }
      }
    }
  }
  return res;
}

}  // namespace blendmetric
