#include "studio_app.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <nlohmann/json.hpp>
#include <random>

#include "blendmetric/assistant/expression_pruning.h"
#include "blendmetric/assistant/fit_reference.h"
#include "blendmetric/evaluation/clustering.h"
#include "blendmetric/evaluation/embedding.h"
#include "blendmetric/features/landmarks.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/embedded_assets.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/report/colormap.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/weight_list.h"
#include "render/face_renderer.h"
#include "render/image_annotation.h"

namespace fs = std::filesystem;

namespace blendmetric::studio {
namespace {

constexpr float kMorphWidth = 320, kInspectorWidth = 400, kStatusHeight = 24;

ImTextureID as_texture(unsigned id) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(id)); }

ImU32 rgb(const Rgb& c, int alpha = 255) { return IM_COL32(c[0], c[1], c[2], alpha); }

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

bool is_csv(const std::string& p) { return fs::path(p).extension() == ".csv"; }
bool is_obj(const std::string& p) { return fs::path(p).extension() == ".obj"; }
bool is_metric(const std::string& p) {
  if (fs::path(p).extension() != ".json" || fs::path(p).filename() == "rig.json") return false;
  try {
    return read_file(p).find("\"feature_names\"") != std::string::npos;
  } catch (const std::exception&) {
    return false;
  }
}

Eigen::VectorXd weights_from_map(const Rig& rig, const std::map<std::string, double>& m) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  for (const auto& [name, v] : m) {
    const int k = rig.target_index(name);
    if (k >= 0 && std::isfinite(v)) w[k] = v;
  }
  return project_weights(rig, w);
}

std::map<std::string, double> weights_to_map(const Rig& rig, const Eigen::VectorXd& w) {
  std::map<std::string, double> m;
  for (int k = 0; k < rig.num_targets(); ++k) {
    if (w[k] != 0.0) m[rig.target_names[static_cast<size_t>(k)]] = w[k];
  }
  return m;
}

}  // namespace

StudioApp::StudioApp(const StudioOptions& options) : session_path_(options.session_path) {
  std::string session_error;
  if (!session_path_.empty()) {
    try {
      session_ = load_session(session_path_);
    } catch (const std::exception& e) {
      // Keep the unreadable file (its recent files) beside the one this run will write.
      const fs::path kept = keep_unreadable_session(session_path_);
      session_error = std::string("session not restored: ") + e.what() + (kept.empty() ? "" : "; kept as " + kept.string());
    }
  }
  const std::string rig = !options.rig.empty() ? options.rig : session_.rig;
  metric_path_ = !options.metric.empty() ? options.metric : session_.metric;
  open_rig(rig);
  if (!rig_) open_rig("sample-face");  // the session's rig is gone: start on the sample face
  if (options.rig.empty() || options.rig == session_.rig) {
    editor_->set_all(weights_from_map(*rig_, session_.weights));
    if (!session_.reference_file.empty()) {
      open(session_.reference_file);
    } else if (!session_.reference_weights.empty()) {
      reference_weights_ = weights_from_map(*rig_, session_.reference_weights);
      live_->set_reference(reference_weights_);
      reference_view_->set_positions(blend(*rig_, reference_weights_));
      reference_label_ = "restored reference";
    }
  }
  if (!options.weights.empty()) editor_->set_all(parse_weights(options.weights, *rig_, "--weights"));
  overlay_.field = parse_overlay(!options.overlay.empty() ? options.overlay : session_.overlay, "--overlay");
  overlay_.wireframe = session_.wireframe;
  overlay_.landmarks = session_.landmarks;
  overlay_.isolines = session_.isolines;
  side_by_side_ = session_.side_by_side;
  const std::string expressions = !options.expressions.empty() ? options.expressions : session_.expressions;
  if (!expressions.empty()) load_expressions(expressions);
  last_saved_session_ = session_json(snapshot());
  last_autosave_ = std::chrono::steady_clock::now();
  if (!session_error.empty()) set_status(session_error, true);
}

StudioApp::~StudioApp() {
  job_.stop();
  save_session_now();
}

void StudioApp::set_status(const std::string& text, bool error) {
  status_ = text;
  status_error_ = error;
}

void StudioApp::remember(const std::string& name) { add_recent(session_, name); }

void StudioApp::install_rig(std::unique_ptr<Rig> rig, const std::string& source) {
  job_.stop();
  judge_.reset();
  thumbnails_.clear();
  matrices_ = ExpressionMatrices{};
  for (auto& v : judge_views_) v.reset();
  // Views and distances point into the rig: replace them before the old rig goes.
  current_view_.reset();
  reference_view_.reset();
  live_.reset();
  rig_ = std::move(rig);
  rig_source_ = source;
  editor_ = std::make_unique<WeightEditor>(*rig_);
  LearnedMetric metric;
  if (metric_path_.empty()) {
    metric = default_metric();
  } else {
    try {
      metric = blendmetric::load_metric(metric_path_);
      check_metric_matches(metric, *rig_, metric_path_);
    } catch (const std::exception& e) {
      set_status(std::string(e.what()) + "; using the shipped default metric", true);
      metric_path_.clear();
      metric = default_metric();
    }
  }
  metric_label_ = metric_provenance(metric);
  live_ = std::make_unique<LiveDistances>(*rig_, adapt_metric(metric, *rig_, FeatureOptions{}));
  current_view_ = std::make_unique<FaceView>(*rig_);
  reference_view_ = std::make_unique<FaceView>(*rig_);
  landmarks_ = render::default_landmarks(*rig_);
  current_view_->set_landmarks(landmarks_);
  reference_view_->set_landmarks(landmarks_);
  thumbnail_mesh_ = std::make_unique<render::MeshRenderer>();
  thumbnail_mesh_->set_mesh(rig_->neutral);
  render::expression_bounds(*rig_, front_lo_, front_hi_);  // walks every delta: once per rig
  front_camera_ = render::front_view(front_lo_, front_hi_, 1.0f);
  camera_ = front_camera_;
  camera_framed_ = true;
  reference_weights_ = Eigen::VectorXd::Zero(rig_->num_targets());
  reference_label_ = "neutral";
  last_weights_ = Eigen::VectorXd::Constant(rig_->num_targets(), -1.0);  // forces the first update
}

void StudioApp::open_rig(const std::string& path) {
  try {
    auto rig = std::make_unique<Rig>(load_rig(path));
    install_rig(std::move(rig), path);
    session_.rig = path;
    remember(path);
    set_status("opened " + path + ": " + std::to_string(rig_->num_targets()) + " targets, " +
                   std::to_string(rig_->num_vertices()) + " vertices",
               false);
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::open(const std::string& path) {
  if (path.empty()) return;
  try {
    if (is_csv(path)) {
      load_expressions(path);
    } else if (is_metric(path)) {
      load_metric(path);
    } else if (is_obj(path)) {
      Mesh mesh = read_mesh(path);
      if (rig_ && mesh.num_vertices() == rig_->num_vertices()) {
        live_->set_reference_positions(mesh.vertices);
        reference_view_->set_positions(mesh.vertices);
        current_view_->invalidate_overlay();
        reference_weights_.resize(0);
        reference_label_ = fs::path(path).filename().string();
        session_.reference_file = path;
        set_status("reference face " + path, false);
      } else {
        auto rig = std::make_unique<Rig>();
        rig->name = fs::path(path).stem().string();
        rig->neutral = std::move(mesh);
        rig->deltas.resize(3 * rig->neutral.num_vertices(), 0);
        install_rig(std::move(rig), path);
        session_.rig = path;
        set_status("opened " + path + " as a rig without targets", false);
      }
      remember(path);
    } else {
      open_rig(path);
    }
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::load_metric(const std::string& path) {
  const std::string before = metric_path_;
  metric_path_ = path;
  try {
    LearnedMetric m = path.empty() ? default_metric() : blendmetric::load_metric(path);
    check_metric_matches(m, *rig_, path.empty() ? "default metric" : path);
    metric_label_ = metric_provenance(m);
    const Eigen::VectorXd ref = reference_weights_;
    const Positions ref_positions = live_->reference_positions();
    live_ = std::make_unique<LiveDistances>(*rig_, adapt_metric(m, *rig_, FeatureOptions{}));
    if (ref.size() > 0) {
      live_->set_reference(ref);
    } else {
      live_->set_reference_positions(ref_positions);
    }
    last_weights_.setConstant(-1.0);
    if (matrices_.set.size() > 0) compute_matrices();
    if (!path.empty()) remember(path);
    set_status("metric: " + metric_label_, false);
  } catch (const std::exception& e) {
    metric_path_ = before;
    set_status(e.what(), true);
  }
}

void StudioApp::load_expressions(const std::string& path) {
  try {
    ExpressionMatrices m;
    m.set = read_expression_set(path, *rig_);
    m.path = path;
    job_.stop();
    matrices_ = std::move(m);
    thumbnails_.clear();
    session_.expressions = path;
    remember(path);
    set_status("expressions " + path + ": " + std::to_string(matrices_.set.size()), false);
    compute_matrices();
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::compute_matrices() {
  if (matrices_.set.size() == 0) return;
  auto result = std::make_shared<ExpressionMatrices>(matrices_);
  const LearnedMetric metric = live_->metric();
  const FeatureOptions features = live_->feature_options();
  const Rig& rig = *rig_;
  const int k = clusters_k_;
  job_.start(
      "distance matrices",
      [result, metric, features, &rig, k](JobControl& control) {
        const Eigen::MatrixXd& W = result->set.weights;
        const Eigen::Index m = W.rows();
        FeatureExtractor fx(rig, features);
        std::vector<Eigen::VectorXd> x(static_cast<size_t>(m));
        for (Eigen::Index i = 0; i < m; ++i) {
          if (control.cancel) return;
          const Eigen::VectorXd w = W.row(i).transpose();
          x[static_cast<size_t>(i)] = metric_input(metric, fx.compute(w), w, rig, "metric");
          control.progress = 0.9 * static_cast<double>(i + 1) / static_cast<double>(m);
        }
        // Eq. 6 is symmetric with a zero diagonal: each pair once.
        result->perceptual = Eigen::MatrixXd::Zero(m, m);
        for (Eigen::Index i = 0; i < m; ++i) {
          for (Eigen::Index j = i + 1; j < m; ++j) {
            result->perceptual(i, j) = result->perceptual(j, i) =
                metric.distance(x[static_cast<size_t>(i)], x[static_cast<size_t>(j)]);
          }
        }
        if (control.cancel) return;
        result->euclidean = euclidean_distance_matrix(rig, W);
        result->parametric = parametric_distance_matrix(W);
        if (m >= 3) {
          result->mds = classical_mds(result->perceptual, 2);
          KMeansOptions ko;
          ko.k = std::min<int>(k, static_cast<int>(m));
          result->clusters = kmeans(result->mds, ko).assignment;
        }
        control.progress = 1.0;
      },
      [this, result] { matrices_ = std::move(*result); });
}

void StudioApp::pin_reference() {
  reference_weights_ = editor_->effective();
  live_->set_reference(reference_weights_);
  reference_view_->set_positions(blend(*rig_, reference_weights_));
  current_view_->invalidate_overlay();
  reference_label_ = "pinned mix";
  session_.reference_file.clear();
  last_weights_.setConstant(-1.0);
}

void StudioApp::set_reference_expression(int row) {
  if (row < 0 || row >= matrices_.set.size()) return;
  reference_weights_ = matrices_.set.weights.row(row).transpose();
  live_->set_reference(reference_weights_);
  reference_view_->set_positions(blend(*rig_, reference_weights_));
  current_view_->invalidate_overlay();
  reference_label_ = matrices_.set.ids[static_cast<size_t>(row)];
  session_.reference_file.clear();
  last_weights_.setConstant(-1.0);
}

void StudioApp::load_pair(int reference_row, int other_row) {
  if (other_row < 0 || other_row >= matrices_.set.size()) return;
  set_reference_expression(reference_row);
  editor_->set_all(matrices_.set.weights.row(other_row).transpose());
}

void StudioApp::start_judging(const std::string& triplets_file, const std::string& responses_file, int random_count) {
  try {
    if (matrices_.set.size() < 3) throw InputError("judge mode: load an expression set of at least 3 faces first");
    std::vector<Triplet> triplets;
    std::vector<std::string> ids;
    if (!triplets_file.empty()) {
      triplets = read_triplets(triplets_file, matrices_.set, &ids);
    } else {
      std::mt19937 rng(static_cast<unsigned>(std::chrono::system_clock::now().time_since_epoch().count()));
      const int m = matrices_.set.size();
      std::uniform_int_distribution<int> pick(0, m - 1);
      for (int i = 0; i < random_count; ++i) {
        Triplet t{pick(rng), pick(rng), pick(rng)};
        if (t.ref == t.a || t.ref == t.c || t.a == t.c) {
          --i;
          continue;
        }
        if (t.a > t.c) std::swap(t.a, t.c);
        triplets.push_back(t);
        char id[32];
        std::snprintf(id, sizeof id, "local%04d", i + 1);
        ids.push_back(id);
      }
    }
    char hit[32];
    std::snprintf(hit, sizeof hit, "studio-%lld",
                  static_cast<long long>(std::chrono::system_clock::now().time_since_epoch().count() / 1000000));
    judge_ = std::make_unique<JudgeSession>(matrices_.set, triplets, ids, responses_file, "local", hit,
                                            static_cast<unsigned>(std::random_device{}()));
    for (auto& v : judge_views_) v = std::make_unique<FaceView>(*rig_);
    trial_shown_index_ = -1;
    set_status("judging " + std::to_string(judge_->total()) + " triplets; answers go to " + responses_file, false);
  } catch (const std::exception& e) {
    judge_.reset();
    set_status(e.what(), true);
  }
}

void StudioApp::judge(char choice) {
  if (!judge_ || !judge_->current()) return;
  const double rt = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - trial_shown_).count();
  try {
    judge_->answer(choice, rt);
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::fit_to_reference() {
  auto result = std::make_shared<FitResult>();
  const LearnedMetric metric = live_->metric();  // adapted to the rig
  const Rig& rig = *rig_;
  const Positions reference = live_->reference_positions();
  const Eigen::VectorXd start = editor_->effective();
  const double alpha = fit_alpha_;
  const std::string label = reference_label_;
  job_.start(
      "fit to reference",
      [=, &rig](JobControl& control) {
        const FeatureOptions features = metric_feature_options(metric, {});
        const FitReference ref = reference_from_positions(rig, reference, features, label);
        // The one sequence `fit` runs too: the geometric answer, then Eq. 8 from it.
        ReferenceFitOptions o;
        o.alpha = alpha;
        o.initial_weights = start;
        o.cancel = &control.cancel;
        o.progress = [&control](const std::string&, double f) { control.progress = f; };
        const ReferenceFitSummary s = blendmetric::fit_to_reference(rig, ref, metric, features, o);
        result->has_geometric = s.geometric.has_value();
        if (s.geometric) result->geometric = *s.geometric;
        result->geometric_perceptual_distance = s.geometric_perceptual_distance;
        result->perceptual = *s.perceptual;
        result->report = s.brief_report();
      },
      [this, result] {
        fit_result_ = *result;
        showing_geometric_ = false;
        editor_->set_all(result->perceptual.weights);  // one undo step
        set_status(result->report, false);
      });
}

void StudioApp::show_geometric_fit(bool geometric) {
  if (!fit_result_) return;
  showing_geometric_ = geometric && fit_result_->has_geometric;
  editor_->set_all(showing_geometric_ ? fit_result_->geometric.weights : fit_result_->perceptual.weights);
}

void StudioApp::save_mix_as_expression(const std::string& id, const std::string& file) {
  try {
    if (id.empty()) throw InputError("save mix: give the expression an id");
    // Appends, keeping every byte of the file (its other columns, its number format).
    append_expression(file, *rig_, id, editor_->effective());
    set_status("saved '" + id + "' to " + file, false);
    if (file == matrices_.path) load_expressions(file);
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

Session StudioApp::snapshot() const {
  Session s = session_;
  s.rig = rig_source_;
  s.weights = weights_to_map(*rig_, editor_->values());
  s.reference_weights = reference_weights_.size() > 0 ? weights_to_map(*rig_, reference_weights_)
                                                      : std::map<std::string, double>{};
  if (reference_weights_.size() > 0) s.reference_file.clear();
  s.metric = metric_path_;
  s.overlay = to_string(overlay_.field);
  s.wireframe = overlay_.wireframe;
  s.landmarks = overlay_.landmarks;
  s.isolines = overlay_.isolines;
  s.side_by_side = side_by_side_;
  return s;
}

void StudioApp::save_session_now() {
  if (session_path_.empty() || !rig_) return;
  try {
    const Session s = snapshot();
    save_session(session_path_, s);
    last_saved_session_ = session_json(s);
  } catch (const std::exception& e) {
    set_status(std::string("session not saved: ") + e.what(), true);
  }
}

void StudioApp::wait_for_work() {
  job_.wait();
  if (live_ && sensitivities_pending_) live_->request_sensitivities(last_weights_);
  sensitivities_pending_ = false;
  if (live_) live_->wait_idle();
}

void StudioApp::note_widget(const std::string& name) {
  widgets_[name] = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectMax().x,
                    ImGui::GetItemRectMax().y};
}

std::optional<WidgetRect> StudioApp::widget(const std::string& name) const {
  const auto it = widgets_.find(name);
  if (it == widgets_.end()) return std::nullopt;
  return it->second;
}

void StudioApp::apply_weights_change() {
  const Eigen::VectorXd w = editor_->effective();
  if (w.size() == last_weights_.size() && w == last_weights_) {
    interacting_ = camera_moving_;
    // The weights rest: now is the time for the sensitivities (not during a drag).
    if (sensitivities_pending_) live_->request_sensitivities(w);
    sensitivities_pending_ = false;
    return;
  }
  last_weights_ = w;
  interacting_ = true;
  readout_ = live_->update(w, false);
  sensitivities_pending_ = true;
  current_view_->set_positions(live_->current_positions());  // blended once, by update()
}

// ---------------------------------------------------------------------------------------
// Frame

void StudioApp::frame() {
  widgets_.clear();
  job_.poll();
  if (!job_.error().empty()) set_status(job_.error(), true);
  apply_weights_change();

  const ImGuiIO& io = ImGui::GetIO();
  const float W = io.DisplaySize.x, H = io.DisplaySize.y;
  draw_menu_bar();
  const float top = ImGui::GetFrameHeight();
  const float body = H - top - kStatusHeight;
  draw_morph_panel(0, top, kMorphWidth, body);
  draw_viewport(kMorphWidth, top, W - kMorphWidth - kInspectorWidth, body);
  draw_inspector(W - kInspectorWidth, top, kInspectorWidth, body);
  draw_status_bar(H - kStatusHeight, W);
  if (judge_ && judge_->current()) draw_judge_window();
  draw_file_browser();

  // Keyboard: undo/redo outside text fields.
  if (!io.WantTextInput) {
    const bool ctrl = io.KeyCtrl;
    if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Z), false)) {
      io.KeyShift ? editor_->redo() : editor_->undo();
    }
    if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Y), false)) editor_->redo();
  }

  // Autosave every 5 s when something changed.
  const auto now = std::chrono::steady_clock::now();
  if (!session_path_.empty() && now - last_autosave_ > std::chrono::seconds(5)) {
    last_autosave_ = now;
    if (session_json(snapshot()) != last_saved_session_) save_session_now();
  }
}

bool StudioApp::path_field(const char* label, std::string& path) {
  ImGui::PushID(label);
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 110);
  const bool entered = ImGui::InputText("##path", &path, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("...")) {
    browser_target_ = &path;
    browser_path_ = path.empty() ? fs::current_path().string() : fs::absolute(path).parent_path().string();
    browser_open_ = true;
  }
  ImGui::SameLine();
  const bool clicked = ImGui::Button(label);
  ImGui::PopID();
  return entered || clicked;
}

void StudioApp::draw_menu_bar() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...")) {
      browser_target_ = nullptr;
      browser_path_ = fs::current_path().string();
      browser_open_ = true;
    }
    if (ImGui::MenuItem("Sample face")) open_rig("sample-face");
    if (ImGui::BeginMenu("Recent", !session_.recent.empty())) {
      for (const std::string& r : std::vector<std::string>(session_.recent)) {
        if (ImGui::MenuItem(r.c_str())) open(r);
      }
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Save session")) save_session_now();
    if (ImGui::MenuItem("Quit")) quit_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, editor_->can_undo())) editor_->undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Y", false, editor_->can_redo())) editor_->redo();
    if (ImGui::MenuItem("Reset all weights")) editor_->reset_all();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::MenuItem("Side by side with reference", nullptr, &side_by_side_);
    ImGui::MenuItem("Wireframe", nullptr, &overlay_.wireframe);
    ImGui::MenuItem("Landmarks", nullptr, &overlay_.landmarks);
    if (ImGui::MenuItem("Reset camera")) camera_ = front_camera_, camera_framed_ = true;
    ImGui::EndMenu();
  }
  ImGui::TextDisabled("  %s  |  %d targets, %s  |  metric %s", rig_->name.c_str(), rig_->num_targets(),
                      to_string(rig_->constraint), metric_label_.c_str());
  ImGui::EndMainMenuBar();
}

void StudioApp::draw_morph_panel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Morph targets", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##filter", "filter by name", &filter_);
  if (ImGui::Button("Reset all")) editor_->reset_all();
  ImGui::SameLine();
  ImGui::BeginDisabled(!editor_->can_undo());
  if (ImGui::Button("Undo")) editor_->undo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!editor_->can_redo());
  if (ImGui::Button("Redo")) editor_->redo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::Checkbox("Mirror L/R", &mirror_);
  const Eigen::VectorXd& values = editor_->values();
  if (rig_->constraint == WeightConstraint::kSimplex) {
    ImGui::TextDisabled("simplex: weights sum to %.3f of 1", values.sum());
  } else {
    ImGui::TextDisabled("box: each weight in [0, 1]");
  }
  const std::vector<double> sens = live_->sensitivities();
  double max_sens = 0;
  for (double s : sens) {
    if (std::isfinite(s)) max_sens = std::max(max_sens, std::abs(s));
  }
  ImGui::Separator();

  // Groups by name prefix, in first-appearance order; flat when every group is one target.
  std::vector<std::string> order;
  std::map<std::string, std::vector<int>> groups;
  for (int k = 0; k < rig_->num_targets(); ++k) {
    const std::string& n = rig_->target_names[static_cast<size_t>(k)];
    if (!filter_.empty()) {
      std::string a = n, b = filter_;
      std::transform(a.begin(), a.end(), a.begin(), ::tolower);
      std::transform(b.begin(), b.end(), b.begin(), ::tolower);
      if (a.find(b) == std::string::npos) continue;
    }
    const std::string g = target_group(n);
    if (!groups.count(g)) order.push_back(g);
    groups[g].push_back(k);
  }
  const bool flat = std::all_of(groups.begin(), groups.end(), [](const auto& g) { return g.second.size() == 1; });

  ImGui::BeginChild("sliders");
  auto row = [&](int k) {
    const std::string& name = rig_->target_names[static_cast<size_t>(k)];
    ImGui::PushID(k);
    bool muted = editor_->muted(k), solo = editor_->solo(k);
    ImGui::PushStyleColor(ImGuiCol_Button, muted ? ImVec4(0.7f, 0.3f, 0.2f, 1) : ImGui::GetStyle().Colors[ImGuiCol_Button]);
    if (ImGui::SmallButton("M")) editor_->set_muted(k, !muted);
    ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("mute");
    ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Button, solo ? ImVec4(0.8f, 0.65f, 0.1f, 1) : ImGui::GetStyle().Colors[ImGuiCol_Button]);
    if (ImGui::SmallButton("S")) editor_->set_solo(k, !solo);
    ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("solo");
    ImGui::SameLine();
    float v = static_cast<float>(values[k]);
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 62);
    const bool changed = ImGui::SliderFloat("##w", &v, 0.0f, 1.0f, (name + " %.3f").c_str());
    note_widget("slider:" + name);
    if (ImGui::IsItemActivated()) editor_->begin_edit();
    if (changed) editor_->set(k, v, mirror_, false);
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("%s\nCtrl+click to type a value; the x resets it.\nSensitivity dD/dw: %s",
                        name.c_str(), std::isfinite(sens[static_cast<size_t>(k)]) ?
                                          format("%.4f", sens[static_cast<size_t>(k)]).c_str() : "computing");
    }
    ImGui::SameLine();
    // Sensitivity: a small bar, full at the rig's most sensitive slider.
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float bar_w = 32, bar_h = ImGui::GetFrameHeight();
    const double s = sens[static_cast<size_t>(k)];
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p, ImVec2(p.x + bar_w, p.y + bar_h), IM_COL32(50, 50, 56, 255));
    if (std::isfinite(s) && max_sens > 0) {
      const float f = static_cast<float>(std::abs(s) / max_sens);
      dl->AddRectFilled(ImVec2(p.x, p.y + bar_h * (1 - f)), ImVec2(p.x + bar_w, p.y + bar_h), rgb(viridis(f)));
    }
    ImGui::Dummy(ImVec2(bar_w, bar_h));
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("perceptual sensitivity of %s", name.c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("x")) editor_->reset(k);
    ImGui::PopID();
  };
  if (flat) {
    for (const auto& g : order) row(groups[g][0]);
  } else {
    for (const auto& g : order) {
      ImGui::SetNextItemOpen(!filter_.empty() || order.size() <= 3, ImGuiCond_Appearing);
      if (ImGui::CollapsingHeader((g + " (" + std::to_string(groups[g].size()) + ")").c_str())) {
        for (int k : groups[g]) row(k);
      }
    }
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Save current mix as expression");
  ImGui::SetNextItemWidth(100);
  ImGui::InputText("id", &mix_id_);
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##mixfile", "expressions.csv", &mix_file_);
  if (ImGui::Button("Save mix")) save_mix_as_expression(mix_id_, mix_file_.empty() ? "expressions.csv" : mix_file_);
  ImGui::EndChild();
  ImGui::End();
}

void StudioApp::draw_face_image(FaceView& view, float w, float h, const char* caption, bool interactive) {
  const int pw = std::max(16, static_cast<int>(w)), ph = std::max(16, static_cast<int>(h));
  const Positions* reference = &live_->reference_positions();
  if (camera_framed_) camera_ = render::front_view(front_lo_, front_hi_, static_cast<float>(pw) / static_cast<float>(ph));
  view.draw(pw, ph, camera_, overlay_, reference, interacting_);
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::Image(as_texture(view.texture()), ImVec2(w, h), ImVec2(0, 1), ImVec2(1, 0));
  widgets_[std::string("view:") + caption] = {p.x, p.y, p.x + w, p.y + h};
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddText(ImVec2(p.x + 8, p.y + 6), IM_COL32(230, 230, 230, 255), caption);
  if (interactive && ImGui::IsItemHovered()) {
    const ImGuiIO& io = ImGui::GetIO();
    camera_moving_ = ImGui::IsMouseDragging(ImGuiMouseButton_Left) || ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                     ImGui::IsMouseDragging(ImGuiMouseButton_Middle) || io.MouseWheel != 0;
    if (camera_moving_) camera_framed_ = false;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      render::orbit(camera_, io.MouseDelta.x * 0.01f, io.MouseDelta.y * 0.01f);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
      render::pan(camera_, io.MouseDelta.x / h, io.MouseDelta.y / h);
    }
    if (io.MouseWheel != 0) render::zoom(camera_, std::pow(0.9f, io.MouseWheel));
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) camera_ = front_camera_, camera_framed_ = true;
  }
  if (overlay_.field != OverlayField::kNone) {
    // Colour bar at the right edge with the range's ends and middle.
    const float bx = p.x + w - 54, by = p.y + h * 0.25f, bh = h * 0.5f;
    const auto& r = view.range();
    for (int i = 0; i < 64; ++i) {
      const double t = 1.0 - i / 63.0;
      const Rgb c = view.signed_overlay() ? diverging(t) : viridis(t);
      dl->AddRectFilled(ImVec2(bx, by + bh * i / 64.0f), ImVec2(bx + 12, by + bh * (i + 1) / 64.0f), rgb(c));
    }
    dl->AddText(ImVec2(bx + 15, by - 6), IM_COL32(235, 235, 235, 255), render::format_value(r.max).c_str());
    dl->AddText(ImVec2(bx + 15, by + bh * 0.5f - 6), IM_COL32(235, 235, 235, 255),
                render::format_value(0.5 * (r.min + r.max)).c_str());
    dl->AddText(ImVec2(bx + 15, by + bh - 6), IM_COL32(235, 235, 235, 255), render::format_value(r.min).c_str());
    dl->AddText(ImVec2(bx - 10, by - 22), IM_COL32(235, 235, 235, 255), to_string(overlay_.field));
  }
}

void StudioApp::draw_viewport(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Viewport", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  int field = static_cast<int>(overlay_.field);
  ImGui::SetNextItemWidth(130);
  if (ImGui::BeginCombo("overlay", to_string(overlay_.field))) {
    for (size_t i = 0; i < overlay_names().size(); ++i) {
      if (ImGui::Selectable(overlay_names()[i].c_str(), field == static_cast<int>(i))) {
        overlay_.field = static_cast<OverlayField>(i);
        overlay_.automatic_range = true;
      }
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::Checkbox("auto range", &overlay_.automatic_range);
  if (!overlay_.automatic_range) {
    ImGui::SameLine();
    float r[2] = {static_cast<float>(overlay_.range.min), static_cast<float>(overlay_.range.max)};
    ImGui::SetNextItemWidth(150);
    if (ImGui::DragFloat2("range", r, 0.001f * std::max(1e-6f, std::abs(r[1] - r[0])) + 1e-6f)) {
      overlay_.range = {r[0], std::max(r[1], r[0] + 1e-9f)};
    }
  } else {
    overlay_.range = current_view_->range();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::SliderInt("isolines", &overlay_.isolines, 0, 20);
  ImGui::SameLine();
  ImGui::Checkbox("wire", &overlay_.wireframe);
  ImGui::SameLine();
  ImGui::Checkbox("landmarks", &overlay_.landmarks);
  ImGui::SameLine();
  ImGui::Checkbox("reference", &side_by_side_);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (side_by_side_) {
    const float half = (avail.x - ImGui::GetStyle().ItemSpacing.x) / 2;
    draw_face_image(*current_view_, half, avail.y, "current", true);
    ImGui::SameLine();
    draw_face_image(*reference_view_, half, avail.y, ("reference: " + reference_label_).c_str(), true);
  } else {
    draw_face_image(*current_view_, avail.x, avail.y, "current", true);
  }
  ImGui::End();
}

void StudioApp::draw_inspector(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Inspector", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (job_.running()) {
    ImGui::ProgressBar(static_cast<float>(job_.progress()), ImVec2(-70, 0), job_.label().c_str());
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) job_.cancel();
  }
  const ImVec2 tab_row = ImGui::GetCursorScreenPos();
  if (ImGui::BeginTabBar("tabs")) {
    struct Tab {
      const char* name;
      void (StudioApp::*draw)();
    } tabs[] = {{"Distances", &StudioApp::draw_distances_tab},
                {"Expressions", &StudioApp::draw_matrix_tab},
                {"Metric", &StudioApp::draw_metric_tab},
                {"Judge", &StudioApp::draw_judge_tab}};
    // Tab rectangles as ImGui lays them out (label + frame padding, inner spacing between),
    // recorded for synthetic clicks: a closed tab leaves no item rectangle behind.
    const ImGuiStyle& style = ImGui::GetStyle();
    ImVec2 at = tab_row;
    for (const Tab& t : tabs) {
      const float tw = ImGui::CalcTextSize(t.name).x + 2 * style.FramePadding.x;
      widgets_[std::string("tab:") + t.name] = {at.x, at.y, at.x + tw, at.y + ImGui::GetFrameHeight()};
      at.x += tw + style.ItemInnerSpacing.x;
    }
    for (const Tab& t : tabs) {
      const bool open = ImGui::BeginTabItem(t.name);
      if (open) {
        (this->*t.draw)();
        ImGui::EndTabItem();
      }
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
}

void StudioApp::draw_distances_tab() {
  ImGui::Text("Reference: %s", reference_label_.c_str());
  if (ImGui::Button("Pin current")) pin_reference();
  note_widget("button:pin");
  ImGui::SameLine();
  if (ImGui::Button("Neutral")) {
    reference_weights_ = Eigen::VectorXd::Zero(rig_->num_targets());
    live_->set_reference(reference_weights_);
    reference_view_->set_positions(rig_->neutral.vertices);
    current_view_->invalidate_overlay();
    reference_label_ = "neutral";
    last_weights_.setConstant(-1.0);
  }
  if (matrices_.set.size() > 0) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##refexpr", "from expression set")) {
      for (int i = 0; i < matrices_.set.size(); ++i) {
        if (ImGui::Selectable(matrices_.set.ids[static_cast<size_t>(i)].c_str())) set_reference_expression(i);
      }
      ImGui::EndCombo();
    }
  }
  ImGui::TextDisabled("or a face file (OBJ, the rig's topology):");
  if (path_field("Load face", reference_file_field_)) open(reference_file_field_);
  ImGui::Separator();
  ImGui::TextWrapped("Perceptual metric: %s", metric_label_.c_str());
  if (ImGui::BeginTable("readout", 2, ImGuiTableFlags_BordersInnerH)) {
    ImGui::TableSetupColumn("metric", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("distance", ImGuiTableColumnFlags_WidthFixed, 90);
    auto line = [](const char* name, double v, const char* help) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(name);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", help);
      ImGui::TableNextColumn();
      if (std::isfinite(v)) {
        ImGui::Text("%.5f", v);
      } else {
        ImGui::TextDisabled("n/a");
      }
    };
    line("Perceptual", readout_.perceptual, ("Eq. 6 with the loaded metric, " + metric_label_).c_str());
    line("Euclidean (mean vertex distance)", readout_.euclidean, "unit-box units, over the feature region");
    line("Parametric (|w - w_ref|)", readout_.parametric, "n/a when the reference is a face file");
    ImGui::EndTable();
  }
  draw_fit_section();
  ImGui::Separator();
  ImGui::TextUnformatted("Which slider matters: dD/dw per target");
  if (live_->busy()) {
    ImGui::SameLine();
    ImGui::TextDisabled("(updating)");
  }
  const std::vector<double> sens = live_->sensitivities();
  std::vector<int> order(sens.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double sa = std::isfinite(sens[static_cast<size_t>(a)]) ? std::abs(sens[static_cast<size_t>(a)]) : -1;
    const double sb = std::isfinite(sens[static_cast<size_t>(b)]) ? std::abs(sens[static_cast<size_t>(b)]) : -1;
    return sa > sb;
  });
  double max_s = 0;
  for (double s : sens) {
    if (std::isfinite(s)) max_s = std::max(max_s, std::abs(s));
  }
  ImGui::BeginChild("sensitivity");
  for (int k : order) {
    const double s = sens[static_cast<size_t>(k)];
    ImGui::TextUnformatted(rig_->target_names[static_cast<size_t>(k)].c_str());
    ImGui::SameLine(170);
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float bw = ImGui::GetContentRegionAvail().x - 70, bh = ImGui::GetTextLineHeight();
    if (std::isfinite(s) && max_s > 0) {
      const float f = static_cast<float>(std::abs(s) / max_s);
      ImGui::GetWindowDrawList()->AddRectFilled(p, ImVec2(p.x + bw * f, p.y + bh),
                                                s >= 0 ? IM_COL32(200, 90, 70, 255) : IM_COL32(70, 120, 200, 255));
    }
    ImGui::Dummy(ImVec2(bw, bh));
    ImGui::SameLine();
    if (std::isfinite(s)) {
      ImGui::Text("%+.3f", s);
    } else {
      ImGui::TextDisabled("...");
    }
  }
  ImGui::EndChild();
}

void StudioApp::draw_fit_section() {
  ImGui::Separator();
  ImGui::BeginDisabled(job_.running());
  if (ImGui::Button("Fit to reference")) fit_to_reference();
  note_widget("button:fit");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    ImGui::SetTooltip("Find the weights whose face is perceptually closest to the reference (Eq. 8),\n"
                      "starting from the current sliders; the result is one undoable step.");
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  float alpha = static_cast<float>(fit_alpha_);
  if (ImGui::DragFloat("L1 alpha", &alpha, 0.001f, 0.0f, 10.0f, "%.3f")) fit_alpha_ = std::max(0.0f, alpha);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("alpha > 0 prefers fewer targets (sparse weights)");
  if (!fit_result_) return;
  const FitResult& f = *fit_result_;
  if (ImGui::BeginTable("fit", 3, ImGuiTableFlags_BordersInnerH)) {
    ImGui::TableSetupColumn("");
    ImGui::TableSetupColumn("perceptual fit");
    ImGui::TableSetupColumn("geometric fit");
    ImGui::TableHeadersRow();
    auto row = [](const char* name, double a, double b, const char* fmt) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(name);
      ImGui::TableNextColumn();
      ImGui::Text(fmt, a);
      ImGui::TableNextColumn();
      ImGui::Text(fmt, b);
    };
    row("perceptual distance", f.perceptual.distance, f.geometric_perceptual_distance, "%.5f");
    row("vertex RMS", f.perceptual.vertex_rms, f.geometric.vertex_rms, "%.5f");
    row("non-zero weights", f.perceptual.nonzero, f.geometric.nonzero, "%.0f");
    row("seconds", f.perceptual.seconds, f.geometric.seconds, "%.3f");
    ImGui::EndTable();
  }
  ImGui::TextDisabled("before: %.5f; %d iterations, %s", f.perceptual.distance_before, f.perceptual.iterations,
                      f.perceptual.converged ? "converged" : f.perceptual.message.c_str());
  bool geometric = showing_geometric_;
  if (ImGui::Checkbox("show the geometric fit", &geometric)) show_geometric_fit(geometric);
  ImGui::SameLine();
  if (ImGui::Button("difference overlay")) overlay_.field = OverlayField::kDistance;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("per-vertex distance between the current face and the reference");
}

unsigned StudioApp::thumbnail(int row) {
  auto& t = thumbnails_[row];
  if (!t) {
    t = std::make_unique<render::RenderTarget>(4);
    thumbnail_mesh_->set_positions(blend(*rig_, matrices_.set.weights.row(row).transpose()));
    t->begin(96, 96, {0.16f, 0.16f, 0.18f, 1.0f});
    thumbnail_mesh_->draw(front_camera_, 1.0f, render::DrawStyle{});
    t->resolve();
  }
  return t->texture();
}

void StudioApp::draw_matrix_tab() {
  if (path_field("Load", expressions_field_)) load_expressions(expressions_field_);
  const ExpressionSet& set = matrices_.set;
  if (set.size() == 0) {
    ImGui::TextWrapped("Load an expression set (id,<target weights> CSV, e.g. from `blendmetric select` or "
                       "an experiment report's expressions.csv) to see its distance matrices.");
    return;
  }
  ImGui::Text("%s: %d expressions", fs::path(matrices_.path).filename().c_str(), set.size());
  ImGui::RadioButton("Euclidean", &matrix_kind_, 0);
  ImGui::SameLine();
  ImGui::RadioButton("Parametric", &matrix_kind_, 1);
  ImGui::SameLine();
  ImGui::RadioButton("Perceptual", &matrix_kind_, 2);
  const Eigen::MatrixXd& D = matrix_kind_ == 0 ? matrices_.euclidean : matrix_kind_ == 1 ? matrices_.parametric
                                                                                          : matrices_.perceptual;
  if (D.rows() != set.size()) {
    ImGui::TextDisabled(job_.running() ? "computing..." : "not computed");
    if (!job_.running() && ImGui::Button("Compute")) compute_matrices();
    return;
  }
  const int m = set.size();
  const bool axis_faces = m <= 24;
  const float thumb = axis_faces ? std::min(28.0f, 300.0f / m) : 0.0f;
  const float side = std::min(ImGui::GetContentRegionAvail().x - thumb - 4, 330.0f);
  const float cell = side / m;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 grid(origin.x + thumb + 2, origin.y + thumb + 2);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const double dmax = std::max(D.maxCoeff(), 1e-12);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const ImVec2 a(grid.x + j * cell, grid.y + i * cell);
      dl->AddRectFilled(a, ImVec2(a.x + cell, a.y + cell), rgb(viridis(D(i, j) / dmax)));
    }
    if (axis_faces) {
      dl->AddImage(as_texture(thumbnail(i)), ImVec2(origin.x, grid.y + i * cell), ImVec2(origin.x + thumb, grid.y + i * cell + thumb),
                   ImVec2(0, 1), ImVec2(1, 0));
      dl->AddImage(as_texture(thumbnail(i)), ImVec2(grid.x + i * cell, origin.y), ImVec2(grid.x + i * cell + thumb, origin.y + thumb),
                   ImVec2(0, 1), ImVec2(1, 0));
    }
  }
  ImGui::SetCursorScreenPos(grid);
  ImGui::InvisibleButton("matrix", ImVec2(side, side));
  widgets_["matrix"] = {grid.x, grid.y, grid.x + side, grid.y + side};
  if (ImGui::IsItemHovered()) {
    const ImVec2 mp = ImGui::GetIO().MousePos;
    const int j = std::clamp(static_cast<int>((mp.x - grid.x) / cell), 0, m - 1);
    const int i = std::clamp(static_cast<int>((mp.y - grid.y) / cell), 0, m - 1);
    ImGui::BeginTooltip();
    ImGui::Text("reference %s, other %s: %.5f", set.ids[static_cast<size_t>(i)].c_str(), set.ids[static_cast<size_t>(j)].c_str(),
                D(i, j));
    ImGui::Image(as_texture(thumbnail(i)), ImVec2(96, 96), ImVec2(0, 1), ImVec2(1, 0));
    ImGui::SameLine();
    ImGui::Image(as_texture(thumbnail(j)), ImVec2(96, 96), ImVec2(0, 1), ImVec2(1, 0));
    ImGui::TextDisabled("click: load the pair into the two views");
    ImGui::EndTooltip();
    if (ImGui::IsItemClicked()) load_pair(i, j);
  }
  ImGui::TextDisabled("rows: reference, columns: other; 0 to %.4g", dmax);

  // Perceptual pruning (paper 5.1): which expressions a threshold would keep.
  ImGui::SetNextItemWidth(120);
  float t = static_cast<float>(prune_threshold_);
  if (ImGui::DragFloat("prune threshold", &t, 0.001f * static_cast<float>(dmax), 0.0f, static_cast<float>(dmax), "%.4g")) {
    prune_threshold_ = std::max(0.0f, t);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("keep a small subset so every removed face is within T of a kept one (perceptual matrix)");
  prune_.reset();
  if (prune_threshold_ > 0 && matrices_.perceptual.rows() == m) {
    const Eigen::MatrixXd sym = 0.5 * (matrices_.perceptual + matrices_.perceptual.transpose());
    prune_ = prune_by_threshold(sym, prune_threshold_);
    const PruneSummary& p = *prune_;
    ImGui::SameLine();
    ImGui::Text("keeps %zu of %d", p.kept.size(), m);
    // Removed expressions get a red cross over their row and column on the matrix.
    for (int i = 0; i < m; ++i) {
      if (p.representative[static_cast<size_t>(i)] == i) continue;
      const ImVec2 a(grid.x + i * cell, grid.y + i * cell);
      dl->AddLine(ImVec2(grid.x, a.y + cell / 2), ImVec2(grid.x + side, a.y + cell / 2), IM_COL32(230, 60, 50, 150), 1.5f);
      dl->AddLine(ImVec2(a.x + cell / 2, grid.y), ImVec2(a.x + cell / 2, grid.y + side), IM_COL32(230, 60, 50, 150), 1.5f);
    }
    if (ImGui::IsItemHovered()) {
      std::string removed;
      for (int i = 0; i < m; ++i) {
        if (p.representative[static_cast<size_t>(i)] != i) {
          removed += set.ids[static_cast<size_t>(i)] + " -> " + set.ids[static_cast<size_t>(p.representative[static_cast<size_t>(i)])] + "\n";
        }
      }
      ImGui::SetTooltip("removed (-> kept representative):\n%s", removed.c_str());
    }
  }

  if (matrices_.mds.rows() == m) {
    ImGui::Separator();
    ImGui::Text("MDS of the perceptual matrix, k-means clusters");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    if (ImGui::SliderInt("k", &clusters_k_, 2, 8)) {
      KMeansOptions ko;
      ko.k = std::min(clusters_k_, m);
      matrices_.clusters = kmeans(matrices_.mds, ko).assignment;
    }
    const float sw = ImGui::GetContentRegionAvail().x, sh = std::min(220.0f, ImGui::GetContentRegionAvail().y - 4);
    if (sh > 40) {
      const ImVec2 s0 = ImGui::GetCursorScreenPos();
      dl->AddRectFilled(s0, ImVec2(s0.x + sw, s0.y + sh), IM_COL32(30, 30, 34, 255));
      const Eigen::Vector2d lo = matrices_.mds.colwise().minCoeff(), hi = matrices_.mds.colwise().maxCoeff();
      const Eigen::Vector2d span = (hi - lo).cwiseMax(1e-12);
      static const ImU32 palette[] = {IM_COL32(230, 159, 0, 255),  IM_COL32(86, 180, 233, 255), IM_COL32(0, 158, 115, 255),
                                      IM_COL32(240, 228, 66, 255), IM_COL32(0, 114, 178, 255),  IM_COL32(213, 94, 0, 255),
                                      IM_COL32(204, 121, 167, 255), IM_COL32(200, 200, 200, 255)};
      int hovered = -1;
      for (int i = 0; i < m; ++i) {
        const float px = s0.x + 10 + static_cast<float>((matrices_.mds(i, 0) - lo[0]) / span[0]) * (sw - 20);
        const float py = s0.y + 10 + static_cast<float>((matrices_.mds(i, 1) - lo[1]) / span[1]) * (sh - 20);
        const int c = matrices_.clusters.empty() ? 7 : matrices_.clusters[static_cast<size_t>(i)] % 8;
        dl->AddCircleFilled(ImVec2(px, py), 4, palette[c]);
        const ImVec2 mp = ImGui::GetIO().MousePos;
        if (std::abs(mp.x - px) < 5 && std::abs(mp.y - py) < 5) hovered = i;
      }
      ImGui::InvisibleButton("mds", ImVec2(sw, sh));
      if (hovered >= 0 && ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::Text("%s (cluster %d)", set.ids[static_cast<size_t>(hovered)].c_str(),
                    matrices_.clusters.empty() ? 0 : matrices_.clusters[static_cast<size_t>(hovered)] + 1);
        ImGui::Image(as_texture(thumbnail(hovered)), ImVec2(96, 96), ImVec2(0, 1), ImVec2(1, 0));
        ImGui::EndTooltip();
        if (ImGui::IsItemClicked()) editor_->set_all(set.weights.row(hovered).transpose());
      }
    }
  }
}

void StudioApp::draw_metric_tab() {
  const LearnedMetric& m = live_->metric();
  ImGui::TextWrapped("%s", metric_label_.c_str());
  ImGui::TextDisabled("%s", metric_path_.empty() ? "shipped default (assets/metrics/ict-panels-v2.json)" : metric_path_.c_str());
  if (ImGui::BeginTable("prov", 2, ImGuiTableFlags_BordersInnerH)) {
    auto kv = [](const char* k, const std::string& v) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextDisabled("%s", k);
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", v.empty() ? "-" : v.c_str());
    };
    kv("observers", m.observers);
    kv("face", m.face);
    kv("protocol", m.protocol);
    kv("created", m.created);
    kv("training triplets", std::to_string(m.training.tuples));
    for (const auto& [name, acc] : m.accuracy) kv(name.c_str(), format("%.1f%%", 100 * acc));
    ImGui::EndTable();
  }
  if (path_field("Load metric", metric_field_)) load_metric(metric_field_);
  if (!metric_path_.empty() && ImGui::Button("Back to the shipped default")) load_metric("");
  ImGui::Separator();
  ImGui::TextUnformatted("Feature weights (top 20)");
  std::vector<int> order(static_cast<size_t>(m.num_features()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return m.weights[a] > m.weights[b]; });
  const double wmax = std::max(m.weights.maxCoeff(), 1e-12);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  for (size_t r = 0; r < std::min<size_t>(20, order.size()); ++r) {
    const int j = order[r];
    ImGui::TextUnformatted(m.feature_names[static_cast<size_t>(j)].c_str());
    ImGui::SameLine(150);
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float bw = (ImGui::GetContentRegionAvail().x - 60) * static_cast<float>(m.weights[j] / wmax);
    dl->AddRectFilled(p, ImVec2(p.x + bw, p.y + ImGui::GetTextLineHeight()), rgb(viridis(m.weights[j] / wmax)));
    ImGui::Dummy(ImVec2(std::max(bw, 1.0f), ImGui::GetTextLineHeight()));
    ImGui::SameLine();
    ImGui::Text("%.3g", m.weights[j]);
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Quality report of its training labels");
  const fs::path quality = metric_path_.empty() ? fs::path() : fs::path(metric_path_).parent_path() / "quality.json";
  const std::string* text = nullptr;
  if (!quality.empty() && fs::exists(quality)) {
    if (quality_path_ != quality.string()) {
      quality_path_ = quality.string();
      try {
        quality_text_ = nlohmann::json::parse(read_file(quality)).dump(2);
      } catch (const std::exception& e) {
        quality_text_ = e.what();
      }
    }
    text = &quality_text_;
  } else if (metric_path_.empty()) {
    if (const std::string* q = find_embedded_asset("metrics/ict-panels-v2.quality.txt")) text = q;
  }
  if (text) {
    ImGui::BeginChild("quality", ImVec2(0, 0), true);
    ImGui::TextUnformatted(text->c_str());
    ImGui::EndChild();
  } else {
    ImGui::TextDisabled("none beside the metric (an experiment report keeps quality.json next to metric.json)");
  }
}

void StudioApp::draw_judge_tab() {
  ImGui::TextWrapped("Run a triplet experiment here: which of two faces is more like the one in the middle? "
                     "Each answer is appended to the responses file and flushed to disk before the next question.");
  if (matrices_.set.size() < 3) {
    ImGui::TextDisabled("Load an expression set in the Expressions tab first.");
    return;
  }
  ImGui::TextDisabled("triplets.csv (empty: random triplets of the set)");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##triplets", &judge_triplets_);
  ImGui::SetNextItemWidth(120);
  ImGui::InputInt("random triplets", &judge_random_count_);
  judge_random_count_ = std::clamp(judge_random_count_, 1, 10000);
  ImGui::TextDisabled("responses file");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##responses", &judge_responses_);
  if (ImGui::Button("Start judging")) start_judging(judge_triplets_, judge_responses_, judge_random_count_);
  note_widget("button:judge");
  if (judge_) ImGui::Text("%d of %d answered -> %s", judge_->answered(), judge_->total(), judge_->responses_path().c_str());
}

void StudioApp::draw_judge_window() {
  const JudgeTrial* t = judge_->current();
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::Begin("Judge", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const int index = judge_->answered();
  if (trial_shown_index_ != index) {
    const int rows[3] = {t->a, t->ref, t->c};
    for (int i = 0; i < 3; ++i) judge_views_[i]->set_positions(blend(*rig_, matrices_.set.weights.row(rows[i]).transpose()));
    trial_shown_ = std::chrono::steady_clock::now();
    trial_shown_index_ = index;
  }
  ImGui::Text("Question %d of %d. Which face, A or C, is more similar to the one in the middle?", index + 1, judge_->total());
  ImGui::TextDisabled("Keys: Left arrow or A for A, Right arrow or C for C.");
  const float side = std::min((ImGui::GetContentRegionAvail().x - 40) / 3, ImGui::GetContentRegionAvail().y - 80);
  const render::Camera& cam = front_camera_;
  const char* captions[3] = {"A", "reference", "C"};
  for (int i = 0; i < 3; ++i) {
    judge_views_[i]->draw(static_cast<int>(side), static_cast<int>(side), cam, OverlaySettings{}, nullptr);
    if (i > 0) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::Image(as_texture(judge_views_[i]->texture()), ImVec2(side, side), ImVec2(0, 1), ImVec2(1, 0));
    ImGui::TextUnformatted(captions[i]);
    ImGui::EndGroup();
  }
  if (ImGui::Button("A is more similar", ImVec2(side, 40))) judge('a');
  note_widget("button:judge-a");
  ImGui::SameLine(2 * side + 2 * ImGui::GetStyle().ItemSpacing.x + ImGui::GetStyle().WindowPadding.x);
  if (ImGui::Button("C is more similar", ImVec2(side, 40))) judge('c');
  note_widget("button:judge-c");
  if (ImGui::Button("Stop")) judge_.reset();
  if (judge_ && !io.WantTextInput) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow), false) ||
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_A), false)) {
      judge('a');
    } else if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow), false) ||
               ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_C), false)) {
      judge('c');
    }
  }
  ImGui::End();
}

void StudioApp::draw_file_browser() {
  if (browser_open_) {
    ImGui::OpenPopup("Open file");
    browser_open_ = false;
  }
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal("Open file")) return;
  ImGui::TextDisabled("A rig folder, an ICT-FaceKit folder, a .gltf/.glb, an OBJ, expressions.csv or metric.json");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##browser", &browser_path_);
  ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() - 4), true);
  std::error_code ec;
  const fs::path dir = fs::is_directory(browser_path_, ec) ? fs::path(browser_path_) : fs::path(browser_path_).parent_path();
  if (ImGui::Selectable("..")) browser_path_ = fs::absolute(dir).parent_path().string();
  std::vector<fs::directory_entry> entries;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    entries.push_back(*it);
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    if (a.is_directory() != b.is_directory()) return a.is_directory();
    return a.path().filename() < b.path().filename();
  });
  for (const auto& e : entries) {
    const std::string label = e.path().filename().string() + (e.is_directory() ? "/" : "");
    if (ImGui::Selectable(label.c_str(), false, ImGuiSelectableFlags_AllowDoubleClick)) {
      browser_path_ = e.path().string();
    }
  }
  ImGui::EndChild();
  if (ImGui::Button("Open", ImVec2(120, 0))) {
    if (browser_target_) {
      *browser_target_ = browser_path_;
    } else {
      open(browser_path_);
    }
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(120, 0))) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

void StudioApp::draw_status_bar(float y, float w) {
  ImGui::SetNextWindowPos(ImVec2(0, y));
  ImGui::SetNextWindowSize(ImVec2(w, kStatusHeight));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  if (status_error_) {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", status_.c_str());
  } else {
    ImGui::TextDisabled("%s", status_.c_str());
  }
  ImGui::End();
}

}  // namespace blendmetric::studio
