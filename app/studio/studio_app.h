// Blendmetric Studio's UI and state: one instance per window (or headless host). The host
// owns the GL context and Dear ImGui's platform side; it calls frame() between
// ImGui::NewFrame() and ImGui::Render().
#pragma once

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "background_job.h"
#include "blendmetric/assistant/expression_pruning.h"
#include "blendmetric/assistant/geometric_fit.h"
#include "blendmetric/assistant/perceptual_fit.h"
#include "blendmetric/assistant/reference_fit.h"
#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/rig/expression_set.h"
#include "face_view.h"
#include "judge_session.h"
#include "live_distances.h"
#include "session.h"
#include "weight_editor.h"

namespace blendmetric::studio {

struct StudioOptions {
  std::string rig;          // empty: the session's, else the sample face
  std::string metric;       // empty: the session's, else the shipped default
  std::string expressions;  // empty: the session's
  std::string weights;      // "w1,w2,..." to start from; empty: the session's
  std::string overlay;      // empty: the session's
  std::filesystem::path session_path;  // empty: no session is restored or saved
};

// Screen rectangle of a widget in the last frame (for synthetic input in tests).
struct WidgetRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float cx() const { return 0.5f * (x0 + x1); }
  float cy() const { return 0.5f * (y0 + y1); }
};

// The expression set of the matrix panel with its distance matrices.
struct ExpressionMatrices {
  ExpressionSet set;
  std::string path;
  Eigen::MatrixXd euclidean, parametric, perceptual;  // [reference][other]; empty until computed
  Eigen::MatrixXd mds;                                // M x 2 of the perceptual matrix
  std::vector<int> clusters;                          // k-means on mds
};

class StudioApp {
 public:
  explicit StudioApp(const StudioOptions& options);
  ~StudioApp();  // saves the session
  StudioApp(const StudioApp&) = delete;
  StudioApp& operator=(const StudioApp&) = delete;

  void frame();

  // Opens a rig folder/rig.json/ICT folder/"sample-face", an OBJ (a reference face when
  // it has the rig's vertex count, else a rig without targets), an expressions CSV or a
  // metric.json, by what the path is. Errors go to the status line, never throw.
  void open(const std::string& path);
  void open_rig(const std::string& path);
  void load_expressions(const std::string& path);
  void load_metric(const std::string& path);  // empty: the shipped default
  void pin_reference();                       // the current face becomes the reference
  void set_reference_expression(int row);
  void load_pair(int reference_row, int other_row);  // matrix cell click
  void compute_matrices();                    // background job
  void start_judging(const std::string& triplets_file, const std::string& responses_file, int random_count);
  void judge(char choice);                    // answer the shown triplet
  void save_mix_as_expression(const std::string& id, const std::string& file);
  // The assistant (Eq. 8): fits the weights to the reference perceptually (and
  // geometrically, for comparison) on a background job; the result replaces the sliders
  // as one undoable step.
  void fit_to_reference();
  // Shows the geometric fit's weights instead of the perceptual one's (or back).
  void show_geometric_fit(bool geometric);
  void save_session_now();
  // Finishes background work (matrices, sensitivities) so a test or screenshot sees results.
  void wait_for_work();

  // State, for hosts and tests.
  const Rig& rig() const { return *rig_; }
  WeightEditor& editor() { return *editor_; }
  const DistanceReadout& distances() const { return readout_; }
  std::vector<double> sensitivities() const { return live_->sensitivities(); }
  const LearnedMetric& metric() const { return live_->metric(); }
  const std::string& metric_label() const { return metric_label_; }
  OverlaySettings& overlay() { return overlay_; }
  const ExpressionMatrices& matrices() const { return matrices_; }
  const JudgeSession* judge_session() const { return judge_.get(); }
  struct FitResult {
    PerceptualFitSummary perceptual;
    GeometricFitSummary geometric;
    bool has_geometric = false;
    double geometric_perceptual_distance = 0;  // D at the geometric fit's weights
    std::string report;                        // ReferenceFitSummary::brief_report()
  };
  const std::optional<FitResult>& fit_result() const { return fit_result_; }
  bool busy() const { return job_.running(); }
  // The matrix panel's pruning threshold (0: none) and what it keeps, as last drawn.
  void set_prune_threshold(double t) { prune_threshold_ = t; }
  const std::optional<PruneSummary>& prune() const { return prune_; }
  const std::string& status() const { return status_; }
  const Session& session() const { return session_; }
  std::optional<WidgetRect> widget(const std::string& name) const;
  bool quit_requested() const { return quit_; }
  const FaceView& current_view() const { return *current_view_; }
  const Eigen::VectorXd& reference_weights() const { return reference_weights_; }

 private:
  void install_rig(std::unique_ptr<Rig> rig, const std::string& source);
  void apply_weights_change();
  void remember(const std::string& name);
  void set_status(const std::string& text, bool error);
  Session snapshot() const;

  void draw_menu_bar();
  void draw_morph_panel(float x, float y, float w, float h);
  void draw_viewport(float x, float y, float w, float h);
  void draw_inspector(float x, float y, float w, float h);
  void draw_distances_tab();
  void draw_fit_section();
  void draw_matrix_tab();
  void draw_metric_tab();
  void draw_judge_tab();
  void draw_judge_window();
  void draw_file_browser();
  void draw_status_bar(float y, float w);
  void draw_face_image(FaceView& view, float w, float h, const char* caption, bool interactive);
  unsigned thumbnail(int row);
  bool path_field(const char* label, std::string& path);
  // Records the last ImGui item's rectangle under `name` (see widget()).
  void note_widget(const std::string& name);

  std::filesystem::path session_path_;
  Session session_;
  std::string last_saved_session_;
  std::chrono::steady_clock::time_point last_autosave_;

  std::unique_ptr<Rig> rig_;
  std::string rig_source_;
  std::unique_ptr<WeightEditor> editor_;
  std::unique_ptr<LiveDistances> live_;
  std::string metric_path_, metric_label_;
  Eigen::VectorXd last_weights_;
  bool sensitivities_pending_ = false;  // weights changed since the last request
  bool interacting_ = false;            // weights or camera moving: views draw fast
  bool camera_moving_ = false;
  DistanceReadout readout_;
  Eigen::VectorXd reference_weights_;  // empty when the reference is a file
  std::string reference_label_ = "neutral";
  std::vector<int> landmarks_;

  std::unique_ptr<FaceView> current_view_, reference_view_;
  render::Camera camera_, front_camera_;  // the view, and its reset (front_view of the rig)
  // The rig's bounds over every expression, and whether the view is the reset front view:
  // then each view is framed for its own aspect, so a wide head is never cropped.
  glm::vec3 front_lo_{0.0f}, front_hi_{0.0f};
  bool camera_framed_ = true;
  OverlaySettings overlay_;
  bool side_by_side_ = true;
  bool mirror_ = false;
  std::string filter_;

  ExpressionMatrices matrices_;
  int matrix_kind_ = 2;  // 0 Euclidean, 1 parametric, 2 perceptual
  int clusters_k_ = 4;
  double prune_threshold_ = 0;  // 0: no pruning shown
  std::optional<PruneSummary> prune_;
  BackgroundJob job_;
  std::map<int, std::unique_ptr<render::RenderTarget>> thumbnails_;
  std::unique_ptr<render::MeshRenderer> thumbnail_mesh_;

  std::optional<FitResult> fit_result_;
  double fit_alpha_ = 0;
  bool showing_geometric_ = false;
  std::unique_ptr<JudgeSession> judge_;
  std::unique_ptr<FaceView> judge_views_[3];
  std::chrono::steady_clock::time_point trial_shown_;
  int trial_shown_index_ = -1;
  std::string judge_triplets_, judge_responses_ = "responses.csv";
  int judge_random_count_ = 30;

  std::string mix_id_ = "mix1", mix_file_;
  std::string quality_path_, quality_text_;  // the metric panel's quality.json, read once
  std::string reference_file_field_, expressions_field_, metric_field_;
  std::string browser_path_;
  std::string* browser_target_ = nullptr;
  bool browser_open_ = false;

  std::string status_;
  bool status_error_ = false;
  bool quit_ = false;
  std::map<std::string, WidgetRect> widgets_;
};

}  // namespace blendmetric::studio
