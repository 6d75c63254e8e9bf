// The Studio's document: one open rig with everything that points into it, created and
// destroyed together. It holds the rig, the weights the animator edits, the live
// distances to the reference, the reference, the current and reference face views, the
// expression set with its matrices and the background job that reads them (the job is
// the last member, so its thread stops before anything it reads goes). Opening another
// rig replaces the whole document; panels hold only their own UI state and draw one.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/render/camera.h"
#include "blendmetric/rig/rig.h"
#include "blendmetric/studio/background_job.h"
#include "blendmetric/studio/expression_matrices.h"
#include "blendmetric/studio/face_view.h"
#include "blendmetric/studio/live_distances.h"
#include "blendmetric/studio/target_limits.h"
#include "blendmetric/studio/typical_scale.h"
#include "blendmetric/studio/weight_editor.h"

namespace blendmetric::studio {

class RigDocument {
 public:
  // Takes the rig opened from `source` (as load_rig takes it, or an OBJ) and `metric`
  // (not yet adapted to the rig; it must match it, see check_metric_matches), read from
  // `metric_path` (empty: the shipped default). The weights start at zero and the
  // reference is the neutral face. Needs a current GL context (the views' buffers).
  RigDocument(Rig rig, std::string source, const LearnedMetric& metric, std::string metric_path);
  RigDocument(const RigDocument&) = delete;
  RigDocument& operator=(const RigDocument&) = delete;

  // Change stamps, for panels that cache what they derive from the document. Every stamp
  // is unique in the process, so a new document never repeats an old one's.
  // id(): this document (a panel's per-rig state is stale when it differs);
  // generation(): the reference or the metric, what every distance is measured against;
  // expressions_generation(): the expression set (not its matrices arriving).
  std::uint64_t id() const { return id_; }
  std::uint64_t generation() const { return generation_; }
  std::uint64_t expressions_generation() const { return expressions_generation_; }

  const Rig& rig() const { return rig_; }
  const std::string& source() const { return source_; }
  WeightEditor& editor() { return editor_; }
  const WeightEditor& editor() const { return editor_; }
  // Locks and per-target ranges the fit honours (the morph panel edits them).
  TargetLimits& limits() { return limits_; }
  const TargetLimits& limits() const { return limits_; }
  LiveDistances& live() { return *live_; }
  const LiveDistances& live() const { return *live_; }
  const LearnedMetric& metric() const { return live_->metric(); }  // adapted to the rig
  const std::string& metric_path() const { return metric_path_; }  // empty: the shipped default
  const std::string& metric_label() const { return metric_label_; }

  // Once a frame, before drawing: when the editor's effective weights changed, blends the
  // face, updates readout() and the current view; when they rest, asks for the slider
  // sensitivities (never during a drag).
  void update();
  // Whether the last update() saw the weights change (views then draw fast).
  bool weights_moving() const { return weights_moving_; }
  // Whether the views draw fast this frame: the weights moved, or the perceptual readout
  // of moved weights arrived from the worker (that frame shows it at once; the next one
  // redraws the views sharp, which on a software rasteriser takes several frames' time).
  bool views_fast() const { return weights_moving_ || readout_arrived_; }
  // Whether the document needs more frames without input: its job or the distances'
  // worker busy, the weights moved at the last update() or the sensitivities of resting
  // weights not yet asked for, or a view drawn fast waiting to be redrawn sharp.
  bool wants_frames() const;
  // The distances from the current face to the reference at the last update(); on a
  // large rig the perceptual one arrives from the worker a few frames later
  // (perceptual_pending until then).
  const DistanceReadout& readout() const { return readout_; }
  // The rig's typical single-target distances under the current metric (what a readout
  // is relative to); none while they are being computed, off the UI thread.
  std::optional<TypicalDistances> typical() const { return typical_->distances(); }
  // Finishes the background job, the sensitivities of the current weights and the
  // typical distances.
  void wait_for_work();

  // The reference. An expression of the rig (num_targets weights, shown as `label`), the
  // neutral face, the current mix, a row of the expression set (ignored when out of
  // range), or a face of the rig's topology read from `file` (no weights).
  void set_reference(const Eigen::VectorXd& weights, std::string label);
  void set_reference_neutral();
  void pin_current();
  void set_reference_expression(int row);
  void set_reference_face(const Positions& positions, std::string label, std::string file);
  // The matrix cell (reference_row, other_row): that reference and `other` in the editor.
  void load_pair(int reference_row, int other_row);
  // Empty when the reference is a face file.
  const Eigen::VectorXd& reference_weights() const { return reference_weights_; }
  const std::string& reference_label() const { return reference_label_; }
  // The face file of the reference, empty when it is an expression.
  const std::string& reference_file() const { return reference_file_; }

  // Replaces the metric with the one at `path` (empty: the shipped default), keeping the
  // reference. Throws (InputError, or what load_metric throws) and changes nothing when
  // it cannot be read or does not match the rig.
  void load_metric(const std::string& path);

  // The expression set of the matrix panel: replacing it stops the job and drops the old
  // matrices; compute_matrices() starts the job that fills them (`clusters_k` k-means
  // clusters) and tells `report` (optional, on the UI thread) when it finished or was
  // cancelled; recluster() redoes only the clusters.
  const ExpressionMatrices& expressions() const { return expressions_; }
  void set_expressions(ExpressionSet set, std::string path);
  void compute_matrices(int clusters_k, std::function<void(const std::string&)> report = {});
  void recluster(int clusters_k);

  // The face views: the current weights' face and the reference.
  FaceView& current_view() { return current_view_; }
  const FaceView& current_view() const { return current_view_; }
  FaceView& reference_view() { return reference_view_; }
  // The rig's front view at `aspect` (width/height), framing every face it can make, and
  // at aspect 1 (thumbnails, judge mode, the camera reset).
  render::Camera front_view(float aspect) const;
  // The same bounds seen from the side (+x), at `aspect`.
  render::Camera side_view(float aspect) const;
  const render::Camera& front_camera() const { return front_camera_; }

  // The one background job of the document (matrices, fits): both read the rig.
  BackgroundJob& job() { return job_; }
  const BackgroundJob& job() const { return job_; }

 private:
  void adopt_reference(const Eigen::VectorXd& weights, const Positions& positions,
                       std::string label);
  // After any change of the reference or metric: the readout, the sensitivities and the
  // overlay are measured anew at the next update().
  void measure_anew();

  std::uint64_t id_;
  Rig rig_;
  std::string source_;
  WeightEditor editor_;
  TargetLimits limits_;
  std::string metric_path_, metric_label_;
  std::unique_ptr<LiveDistances> live_;  // replaced by load_metric()
  std::unique_ptr<TypicalScale> typical_;
  FaceView current_view_, reference_view_;
  glm::vec3 front_lo_{0.0f}, front_hi_{0.0f};  // expression_bounds() of the rig
  render::Camera front_camera_;

  Eigen::VectorXd reference_weights_;  // empty when the reference is a file
  std::string reference_label_ = "neutral", reference_file_;
  Eigen::VectorXd last_weights_;        // of the last update()
  bool readout_stale_ = true;           // measure at the next update() even if they rest
  bool sensitivities_pending_ = false;  // weights changed since the last request
  bool weights_moving_ = false, readout_arrived_ = false;
  DistanceReadout readout_;

  ExpressionMatrices expressions_;
  std::uint64_t generation_, expressions_generation_;
  BackgroundJob job_;  // last: destroyed (stopped) first
};

}  // namespace blendmetric::studio
