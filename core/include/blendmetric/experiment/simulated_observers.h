// SIMULATED observers: a stand-in for the paper's crowd (section 3.4, and the
// categorisation experiment of 4.4.2) for testing the pipeline end to end. They are
// not people and nothing here is human data; their ids are "simulated-NNN".
//
// They judge from what a person sees of a face, its expression, summarised by the
// blend weights, through this perception model (never the learned feature metric):
//
//   perceived vector    p_k(w) = s_k * w_k^gamma       per target k (w_k < 0 read as 0)
//   perceived distance  D(x, y) = || p(x) - p(y) ||_2
//
// s_k is the target's salience (angry most salient, as the paper found in 4.4.2) and
// gamma < 1 a compressive response to intensity (a weak smile is seen as more than
// half of a full one). Each simulated observer o has
//   - its own salience s_ok = s_k * exp(salience_jitter * N(0,1)), per target;
//   - its own noise level sigma_o = noise_median * exp(noise_log_sd * N(0,1)): every
//     perceived distance is seen as D * exp(sigma_o * N(0,1)), independently per look;
//   - lapses: with probability lapse_rate an answer is a coin flip.
// A triplet answer picks the candidate with the smaller noisy distance. A control
// question (a repeat with A and C swapped) is answered from memory with probability
// control_recall (the same face as before), otherwise judged afresh. A share of the
// observers is careless (every HIT answer random, normal response times) and a share
// too fast (random answers, response times around a second); by default both answer
// the qualification test like normal observers (they try to get in), then misbehave.
// Response times of normal and careless observers are log-normal per question around
// the observer's own median, itself log-normal around rt_median_ms.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "blendmetric/experiment/hit_design.h"
#include "blendmetric/experiment/responses.h"

namespace blendmetric {

struct PerceptionOptions {
  // Salience by target name (case-insensitive); other targets get default_salience.
  std::map<std::string, double> salience = {
      {"angry", 1.5}, {"surprised", 1.2}, {"happy", 1.1}, {"sad", 1.0}, {"bored", 0.8}};
  double default_salience = 1.0;
  double gamma = 0.6;
};

struct PerceptionModel {
  Eigen::VectorXd salience;  // s_k, one per target
  double gamma = 0.6;

  // p_k = s_k * max(w_k, 0)^gamma; `salience_override` (same length) replaces s_k.
  Eigen::VectorXd perceive(const Eigen::VectorXd& weights) const;
  Eigen::VectorXd perceive(const Eigen::VectorXd& weights, const Eigen::VectorXd& s) const;
  // || p(x) - p(y) ||_2 with the model's own salience.
  double distance(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const;
  // M x M matrix of distance() between the rows of `weights` (e.g. ExpressionSet::weights).
  Eigen::MatrixXd distances(const Eigen::MatrixXd& weights) const;
};

// The perception model for a rig's targets.
//
// Inputs:
//   target_names  the rig's target names, in weight-vector order
//   options       salience table, default salience (> 0) and gamma (> 0)
// Throws InputError on a non-positive salience or gamma.
PerceptionModel make_perception_model(const std::vector<std::string>& target_names,
                                      const PerceptionOptions& options = {});

// The noiseless model's answer to a triplet: 'a' when D(ref, a) < D(ref, c), 'c' when
// greater, 0 on an exact tie. Arguments are weight vectors.
char model_choice(const PerceptionModel& model, const Eigen::VectorXd& ref,
                  const Eigen::VectorXd& a, const Eigen::VectorXd& c);

enum class ObserverKind { kNormal, kCareless, kTooFast };
const char* to_string(ObserverKind kind);

struct ObserverModelOptions {
  double noise_median = 0.25;     // median of sigma_o
  double noise_log_sd = 0.4;      // spread of sigma_o across observers (log-normal)
  double salience_jitter = 0.15;  // log-sd of each observer's per-target salience factor
  double lapse_rate = 0.02;       // probability of a random answer
  double careless_share = 0.03;   // share of observers answering HITs at random
  double too_fast_share = 0.02;   // share answering at random in about a second
};

struct SimulatedObserver {
  std::string id;  // "simulated-001", ...
  ObserverKind kind = ObserverKind::kNormal;
  double noise = 0;          // sigma_o
  Eigen::VectorXd salience;  // s_ok
  double rt_median_ms = 0;   // own median response time per question
  double activity = 1;       // relative rate of taking HITs
};

struct SimulationOptions {
  std::uint64_t seed = 1;
  int observers = 173;  // pool size (the paper's 173 subjects)
  int votes_per_triplet = 20;
  int questions_per_hit = 12;
  int controls_per_hit = 2;
  ObserverModelOptions observer;
  double control_recall = 0.6;             // P(a control is answered from memory)
  double rt_median_ms = 20000;             // ~4 min per 12-question HIT, as in the paper
  double rt_observer_log_sd = 0.3;         // spread of observers' own medians
  double rt_question_log_sd = 0.5;         // spread of one observer's times
  double too_fast_rt_median_ms = 800;      // too-fast observers, log-sd 0.3
  double activity_log_sd = 1.0;            // heavy-tailed number of HITs per observer
  bool careless_in_qualification = false;  // careless / too fast also guess the qualification
};

struct SimulatedStudy {
  std::vector<Response> responses;  // qualification rows first, then HITs in plan order
  std::vector<SimulatedObserver> observers;
  HitPlan plan;
  std::vector<HitAssignment> assignments;
};

// Simulates the triplet experiment through the HIT design: plan_hits and
// assign_workers (seeded from options.seed), every observer takes the qualification
// test, then each assignment's HIT is answered question by question.
//
// Inputs:
//   expressions    faces (their weight rows are what the observers see)
//   model          the perception model (make_perception_model)
//   triplets, triplet_ids  the triplet list (canonical orientation) and its ids
//   qualification  the qualification test (qualification_test); may be empty
//   options        see SimulationOptions
// Outputs:
//   responses (rt_ms in milliseconds), the observers with their drawn parameters, the
//   plan and the assignments. The same inputs and seed give the same study.
// Throws InputError on inconsistent options (shares outside [0, 1] or summing above 1,
// a pool too small for the votes, model size not matching the weights).
SimulatedStudy simulate_triplet_study(const ExpressionSet& expressions,
                                      const PerceptionModel& model,
                                      const std::vector<Triplet>& triplets,
                                      const std::vector<std::string>& triplet_ids,
                                      const std::vector<QualificationItem>& qualification,
                                      const SimulationOptions& options = {});

// A pool of SIMULATED observers answering one showing at a time, for studies whose
// questions are chosen as the answers come in (the adaptive study simulation). Draws
// the pool as simulate_triplet_study does; careless and too-fast observers answer at
// random, normal ones through the perception model with lapses.
class SimulatedPanel {
 public:
  SimulatedPanel(const PerceptionModel& model, int observers, const ObserverModelOptions& options,
                 std::uint64_t seed);
  ~SimulatedPanel();
  SimulatedPanel(const SimulatedPanel&) = delete;
  SimulatedPanel& operator=(const SimulatedPanel&) = delete;

  const std::vector<SimulatedObserver>& observers() const { return observers_; }
  // Observer `observer`'s answer, 'a' or 'c', to reference `ref` with `a` and `c` shown
  // (weight vectors).
  char answer(int observer, const Eigen::VectorXd& ref, const Eigen::VectorXd& a,
              const Eigen::VectorXd& c);

 private:
  struct Random;
  PerceptionModel model_;
  ObserverModelOptions options_;
  std::vector<SimulatedObserver> observers_;
  std::unique_ptr<Random> rng_;
};

// The rows of the named targets at weight 1 (the categorisation seeds; the paper's
// happy, angry, surprised and sad), as weight vectors. Names match case-insensitively.
// Throws InputError naming a target the rig lacks.
Eigen::MatrixXd seed_faces(const std::vector<std::string>& target_names,
                           const std::vector<std::string>& seed_names = {"happy", "angry",
                                                                         "surprised", "sad"});

struct CategorisationOptions {
  std::uint64_t seed = 1;
  int observers = 50;  // the paper's 50 subjects
  ObserverModelOptions observer;
};

struct CategorisationResult {
  std::vector<std::string> observer_ids;
  std::vector<ObserverKind> observer_kinds;
  Eigen::MatrixXi assignments;  // observers x faces: index of the chosen seed
  Eigen::MatrixXi votes;        // faces x seeds
  // Majority seed per face: the "experimental clusters". On a tie among the most voted
  // seeds, the one nearest in the noiseless model wins and `tied` is set.
  std::vector<int> clusters;
  std::vector<char> tied;
};

// Simulates the categorisation experiment of 4.4.2: each observer assigns each face to
// the seed with the smallest noisy perceived distance (careless and too-fast observers,
// and lapses, pick a random seed), then the majority per face.
//
// Inputs:
//   faces    weight rows of the faces to categorise (e.g. ExpressionSet::weights)
//   seeds    weight rows of the seeds (seed_faces)
//   model    the perception model
//   options  see CategorisationOptions
// Throws InputError on sizes that do not match or no seeds.
CategorisationResult simulate_categorisation(const Eigen::MatrixXd& faces,
                                             const Eigen::MatrixXd& seeds,
                                             const PerceptionModel& model,
                                             const CategorisationOptions& options = {});

// The noiseless model's nearest seed for each face (row of `faces`).
std::vector<int> model_categories(const Eigen::MatrixXd& faces, const Eigen::MatrixXd& seeds,
                                  const PerceptionModel& model);

}  // namespace blendmetric
