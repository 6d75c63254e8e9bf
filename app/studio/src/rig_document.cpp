#include "blendmetric/studio/rig_document.h"

#include <atomic>
#include <utility>

#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/render/face_renderer.h"

namespace blendmetric::studio {
namespace {

// A stamp never handed out before in this process (ids and generations share it).
std::uint64_t next_stamp() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

// The live distances of `metric` adapted to `rig`; `label` receives how it is named.
std::unique_ptr<LiveDistances> live_distances(const Rig& rig, const LearnedMetric& metric,
                                              std::string& label) {
  bool other_mesh = false;
  LearnedMetric adapted = adapt_metric(metric, rig, FeatureOptions{}, nullptr, &other_mesh);
  label = adapted_metric_name(adapted, false, other_mesh);
  return std::make_unique<LiveDistances>(rig, std::move(adapted));
}

}  // namespace

RigDocument::RigDocument(Rig rig, std::string source, const LearnedMetric& metric,
                         std::string metric_path)
    : id_(next_stamp()),
      rig_(std::move(rig)),
      source_(std::move(source)),
      editor_(rig_),
      limits_(rig_.num_targets()),
      metric_path_(std::move(metric_path)),
      live_(live_distances(rig_, metric, metric_label_)),
      typical_(std::make_unique<TypicalScale>(rig_)),
      current_view_(rig_),
      reference_view_(rig_),
      reference_weights_(Eigen::VectorXd::Zero(rig_.num_targets())),
      last_weights_(Eigen::VectorXd::Zero(rig_.num_targets())),
      generation_(next_stamp()),
      expressions_generation_(next_stamp()) {
  const std::vector<int> landmarks = render::default_landmarks(rig_);
  current_view_.set_landmarks(landmarks);
  reference_view_.set_landmarks(landmarks);
  render::expression_bounds(rig_, front_lo_, front_hi_);      // walks every delta: once per rig
  render::widen_to_head(rig_.neutral, front_lo_, front_hi_);  // the ears in frame too
  front_camera_ = render::front_view(front_lo_, front_hi_, 1.0f);
  typical_->compute(live_->metric(), live_->feature_options());
}

render::Camera RigDocument::front_view(float aspect) const {
  return render::front_view(front_lo_, front_hi_, aspect);
}
render::Camera RigDocument::side_view(float aspect) const {
  return render::side_view(front_lo_, front_hi_, aspect);
}

void RigDocument::update() {
  const Eigen::VectorXd w = editor_.effective();
  if (!readout_stale_ && w.size() == last_weights_.size() && w == last_weights_) {
    weights_moving_ = false;
    const bool was_pending = readout_.perceptual_pending;
    readout_ = live_->readout();  // the perceptual distance the worker finished since
    readout_arrived_ = was_pending && !readout_.perceptual_pending;
    // The weights rest: now is the time for the sensitivities (not during a drag).
    if (sensitivities_pending_) live_->request_sensitivities(w);
    sensitivities_pending_ = false;
    return;
  }
  weights_moving_ = w.size() != last_weights_.size() || w != last_weights_;
  last_weights_ = w;
  readout_stale_ = false;
  readout_arrived_ = false;
  readout_ = live_->update(w, false);
  sensitivities_pending_ = true;
  current_view_.set_positions(live_->current_positions());  // blended once, by update()
}

bool RigDocument::wants_frames() const {
  return job_.running() || live_->busy() || views_fast() || sensitivities_pending_ ||
         current_view_.drawn_fast() || reference_view_.drawn_fast() ||
         current_view_.overlay_busy() || reference_view_.overlay_busy();
}

void RigDocument::wait_for_work() {
  job_.wait();
  if (sensitivities_pending_) live_->request_sensitivities(last_weights_);
  sensitivities_pending_ = false;
  live_->wait_idle();
  typical_->wait();
  readout_ = live_->readout();
  current_view_.wait_overlay();
  reference_view_.wait_overlay();
}

void RigDocument::measure_anew() {
  current_view_.invalidate_overlay();
  readout_stale_ = true;
  generation_ = next_stamp();
}

void RigDocument::adopt_reference(const Eigen::VectorXd& weights, const Positions& positions,
                                  std::string label) {
  reference_weights_ = weights;
  live_->set_reference(reference_weights_);
  reference_view_.set_positions(positions);
  reference_label_ = std::move(label);
  reference_file_.clear();
  measure_anew();
}

void RigDocument::set_reference(const Eigen::VectorXd& weights, std::string label) {
  adopt_reference(weights, blend(rig_, weights), std::move(label));
}

void RigDocument::set_reference_neutral() {
  adopt_reference(Eigen::VectorXd::Zero(rig_.num_targets()), rig_.neutral.vertices, "neutral");
}

void RigDocument::pin_current() { set_reference(editor_.effective(), "pinned mix"); }

void RigDocument::set_reference_expression(int row) {
  if (row < 0 || row >= expressions_.set.size()) return;
  set_reference(expressions_.set.weights.row(row).transpose(),
                expressions_.set.ids[static_cast<size_t>(row)]);
}

void RigDocument::set_reference_face(const Positions& positions, std::string label,
                                     std::string file) {
  live_->set_reference_positions(positions);
  reference_view_.set_positions(positions);
  reference_weights_.resize(0);
  reference_label_ = std::move(label);
  reference_file_ = std::move(file);
  measure_anew();
}

void RigDocument::load_pair(int reference_row, int other_row) {
  if (other_row < 0 || other_row >= expressions_.set.size()) return;
  set_reference_expression(reference_row);
  editor_.set_all(expressions_.set.weights.row(other_row).transpose());
}

void RigDocument::load_metric(const std::string& path) {
  const LearnedMetric m = path.empty() ? default_metric() : blendmetric::load_metric(path);
  check_metric_matches(m, rig_, path.empty() ? "default metric" : path);
  std::string label;
  auto live = live_distances(rig_, m, label);
  if (reference_weights_.size() > 0) {
    live->set_reference(reference_weights_);
  } else {
    live->set_reference_positions(live_->reference_positions());
  }
  live_ = std::move(live);
  metric_path_ = path;
  metric_label_ = std::move(label);
  typical_->compute(live_->metric(), live_->feature_options());
  measure_anew();
}

void RigDocument::set_expressions(ExpressionSet set, std::string path) {
  job_.stop();
  expressions_ = ExpressionMatrices{};
  expressions_.set = std::move(set);
  expressions_.path = std::move(path);
  expressions_generation_ = next_stamp();
}

void RigDocument::compute_matrices(int clusters_k, std::function<void(const std::string&)> report) {
  if (expressions_.set.size() == 0) return;
  auto result = std::make_shared<ExpressionMatrices>(expressions_);
  const LearnedMetric metric = live_->metric();
  const FeatureOptions features = live_->feature_options();
  const Rig& rig = rig_;
  const size_t count = expressions_.set.size();
  job_.start(
      "distance matrices",
      [result, metric, features, &rig, clusters_k](JobControl& control) {
        compute_expression_matrices(rig, metric, features, clusters_k, *result, control);
      },
      [this, result, report, count] {
        expressions_ = std::move(*result);
        if (report) report("distance matrices of " + std::to_string(count) + " expressions ready");
      },
      [report] {
        if (report) report("distance matrices cancelled: none shown (Compute starts them again)");
      });
}

void RigDocument::recluster(int clusters_k) {
  expressions_.clusters = cluster_embedding(expressions_.mds, clusters_k);
}

}  // namespace blendmetric::studio
