// Blendmetric Studio's application: one instance per window (or headless host). The host
// owns the GL context and Dear ImGui's platform side; it calls frame() between
// ImGui::NewFrame() and ImGui::Render().
//
// StudioApp composes the parts: the document (RigDocument: the rig and everything that
// points into it), one class per panel, each with its own UI state and a draw(document)
// (MorphPanel, ViewportPanel, DistancesPanel with its FitPanel, MatrixPanel, MetricPanel,
// JudgePanel, FileBrowser, StatusBar), and the session. It routes the public calls below
// to them; what a panel asks of the application (opening a file may replace the
// document) is applied once the frame's panels have drawn.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/studio/distances_panel.h"
#include "blendmetric/studio/expression_matrices.h"
#include "blendmetric/studio/file_browser.h"
#include "blendmetric/studio/fit_panel.h"
#include "blendmetric/studio/judge_panel.h"
#include "blendmetric/studio/matrix_panel.h"
#include "blendmetric/studio/metric_panel.h"
#include "blendmetric/studio/morph_panel.h"
#include "blendmetric/studio/rig_document.h"
#include "blendmetric/studio/session.h"
#include "blendmetric/studio/status_bar.h"
#include "blendmetric/studio/viewport_panel.h"
#include "blendmetric/studio/widget_rects.h"

namespace blendmetric::studio {

struct StudioOptions {
  std::string rig;  // empty: the session's, else the sample face
  // ICT-FaceKit: another person (RigLoadOptions::identity) for `rig`; unset: the session's
  // person when `rig` is the session's rig, else the generic face.
  std::optional<std::vector<double>> identity;
  std::string metric;                  // empty: the session's, else the shipped default
  std::string expressions;             // empty: the session's
  std::string weights;                 // "w1,w2,..." to start from; empty: the session's
  std::string overlay;                 // empty: the session's
  std::filesystem::path session_path;  // empty: no session is restored or saved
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
  // A rig (an OBJ: a rig without targets), whatever its vertex count; `identity`: an
  // ICT-FaceKit person (RigLoadOptions::identity), refused for other rigs.
  void open_rig(const std::string& path, const std::vector<double>& identity = {});
  // A face of the rig's topology as the reference; an error (in the status line, nothing
  // changed) when its vertex count is not the rig's.
  void load_reference_face(const std::string& path);
  // A File > Recent entry, opened as it was opened before (RecentFile::kind).
  void open_recent(const RecentFile& file);
  void load_expressions(const std::string& path);
  void load_metric(const std::string& path);  // empty: the shipped default
  void pin_reference();                       // the current face becomes the reference
  void set_reference_expression(int row);
  void load_pair(int reference_row, int other_row);  // matrix cell click
  void compute_matrices();                           // background job
  void start_judging(const std::string& triplets_file, const std::string& responses_file,
                     int random_count);
  void judge(char choice);  // answer the shown triplet
  void save_mix_as_expression(const std::string& id, const std::string& file);
  // The assistant (Eq. 8): fits the weights to the reference perceptually (and
  // geometrically, for comparison) on a background job; the result replaces the sliders
  // as one undoable step.
  void fit_to_reference();
  // Shows the geometric fit's weights instead of the perceptual one's (or back).
  void show_geometric_fit(bool geometric);
  void save_session_now();
  // Writes the current mix (the effective weights) to `path`: ".obj" the blended face,
  // ".gltf"/".glb" the rig posed with them (mix_export.h). Errors go to the status line.
  void export_mix(const std::string& path);
  // Finishes background work (matrices, sensitivities) so a test or screenshot sees results.
  void wait_for_work();

  // State, for hosts and tests.
  RigDocument& document() { return *document_; }
  const Rig& rig() const { return document_->rig(); }
  WeightEditor& editor() { return document_->editor(); }
  const DistanceReadout& distances() const { return document_->readout(); }
  std::vector<double> sensitivities() const { return document_->live().sensitivities(); }
  // The Distances tab's readout lines as last drawn (DistancesPanel::shown_readout).
  const std::vector<std::string>& shown_readout() const { return distances_.shown_readout(); }
  const LearnedMetric& metric() const { return document_->metric(); }
  const std::string& metric_label() const { return document_->metric_label(); }
  OverlaySettings& overlay() { return viewport_.overlay(); }
  const ExpressionMatrices& matrices() const { return document_->expressions(); }
  const JudgeSession* judge_session() const { return judge_.session(*document_); }
  using FitResult = studio::FitResult;
  const std::optional<FitResult>& fit_result() const { return distances_.fit().result(*document_); }
  bool busy() const { return document_->job().running(); }
  // The matrix panel's pruning threshold (0: none) and what it keeps, as last drawn.
  void set_prune_threshold(double t) { matrix_.set_prune_threshold(t); }
  const std::optional<PruneSummary>& prune() const { return matrix_.prune(); }
  const std::string& status() const { return status_.text(); }
  const Session& session() const { return session_; }
  std::optional<WidgetRect> widget(const std::string& name) const { return widgets_.find(name); }
  bool quit_requested() const { return quit_; }
  // Whether the host should draw the next frame without waiting for input (the window
  // host otherwise sleeps until an event): the document has work or a view to redraw
  // sharp (RigDocument::wants_frames).
  bool wants_frames() const;
  const FaceView& current_view() const { return document_->current_view(); }
  const Eigen::VectorXd& reference_weights() const { return document_->reference_weights(); }
  TargetLimits& limits() { return document_->limits(); }
  const render::Camera& camera() const { return viewport_.camera(); }

 private:
  class PanelRequests;  // StudioCommands for the panels, applied after they drew

  // Replaces the document with one on `rig`, keeping the metric when it matches.
  void install_rig(Rig rig, const std::string& source);
  void remember(const std::string& path, RecentKind kind);
  void set_status(const std::string& text, bool error);
  Session snapshot() const;

  void draw_menu_bar(RigDocument& doc);
  void draw_inspector(RigDocument& doc, PanelContext& ctx, float x, float y, float w, float h);

  // The document first, so it goes last: the panels' caches of it (thumbnails, judge
  // views) are released while its rig still exists.
  std::unique_ptr<RigDocument> document_;
  std::string initial_metric_path_;  // what the first document opens with

  std::filesystem::path session_path_;
  Session session_;
  std::string last_saved_session_;
  std::chrono::steady_clock::time_point last_autosave_;

  StatusBar status_;
  WidgetRects widgets_;
  FileBrowser browser_;
  std::unique_ptr<PanelRequests> requests_;
  MorphPanel morph_;
  ViewportPanel viewport_;
  DistancesPanel distances_;
  MatrixPanel matrix_;
  MetricPanel metric_;
  JudgePanel judge_;
  bool quit_ = false;
};

}  // namespace blendmetric::studio
