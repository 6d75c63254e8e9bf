#include "blendmetric/studio/studio_app.h"

#include <imgui.h>

#include <cmath>
#include <functional>
#include <map>

#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/weight_list.h"
#include "blendmetric/studio/mix_export.h"

namespace fs = std::filesystem;

namespace blendmetric::studio {
namespace {

constexpr float kMorphWidth = 320, kInspectorWidth = 400, kStatusHeight = 24;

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

// The session's locks and fit ranges onto `limits`, by target name (others ignored).
void restore_limits(const Rig& rig, const Session& session, TargetLimits& limits) {
  for (const std::string& name : session.locked) {
    if (const int k = rig.target_index(name); k >= 0) limits.set_locked(k, true);
  }
  for (const auto& [name, range] : session.ranges) {
    if (const int k = rig.target_index(name); k >= 0) limits.set_range(k, range[0], range[1]);
  }
}

}  // namespace

// The panels' requests. Those that may replace the document (opening files) wait until
// every panel of the frame has drawn, since the panels draw through a reference to it;
// the status line is set at once.
class StudioApp::PanelRequests final : public StudioCommands {
 public:
  explicit PanelRequests(StudioApp& app) : app_(app) {}
  void open(const std::string& path) override {
    later([this, path] { app_.open(path); });
  }
  void open_rig(const std::string& path) {
    later([this, path] { app_.open_rig(path); });
  }
  void open_recent(const RecentFile& file) {
    later([this, file] { app_.open_recent(file); });
  }
  void load_expressions(const std::string& path) override {
    later([this, path] { app_.load_expressions(path); });
  }
  void load_metric(const std::string& path) override {
    later([this, path] { app_.load_metric(path); });
  }
  void save_mix_as_expression(const std::string& id, const std::string& file) override {
    later([this, id, file] { app_.save_mix_as_expression(id, file); });
  }
  void set_status(const std::string& text, bool error) override { app_.set_status(text, error); }
  // Applies the waiting requests in the order they came.
  void run() {
    std::vector<std::function<void()>> now;
    now.swap(pending_);
    for (const auto& request : now) request();
  }

 private:
  void later(std::function<void()> request) { pending_.push_back(std::move(request)); }

  StudioApp& app_;
  std::vector<std::function<void()>> pending_;
};

StudioApp::StudioApp(const StudioOptions& options)
    : session_path_(options.session_path), requests_(std::make_unique<PanelRequests>(*this)) {
  std::string session_error;
  if (!session_path_.empty()) {
    try {
      session_ = load_session(session_path_);
    } catch (const std::exception& e) {
      // Keep the unreadable file (its recent files) beside the one this run will write.
      const fs::path kept = keep_unreadable_session(session_path_);
      session_error = std::string("session not restored: ") + e.what() +
                      (kept.empty() ? "" : "; kept as " + kept.string());
    }
  }
  const std::string rig = !options.rig.empty() ? options.rig : session_.rig;
  // "face", "./face/" and "/home/me/face" name one rig: the session's weights are its.
  const bool session_rig =
      options.rig.empty() || session_path_of(options.rig) == session_path_of(session_.rig);
  initial_metric_path_ = !options.metric.empty() ? options.metric : session_.metric;
  open_rig(rig, options.identity ? *options.identity
                : session_rig    ? session_.identity
                                 : std::vector<double>{});
  if (!document_) {  // the rig is gone or refused: start on the sample face, saying why
    const std::string why = status_.text();
    open_rig("sample-face");
    set_status(why + "; opened the sample face instead", true);
  }
  if (session_rig) {
    document_->editor().set_all(weights_from_map(document_->rig(), session_.weights));
    restore_limits(document_->rig(), session_, document_->limits());
    if (!session_.reference_file.empty()) {
      load_reference_face(session_.reference_file);
    } else if (!session_.reference_weights.empty()) {
      document_->set_reference(weights_from_map(document_->rig(), session_.reference_weights),
                               "restored reference");
    }
  }
  if (!options.weights.empty())
    document_->editor().set_all(parse_weights(options.weights, document_->rig(), "--weights"));
  document_->editor().clear_history();  // the weights it starts from are no edit to undo
  OverlaySettings& overlay = viewport_.overlay();
  overlay.field =
      parse_overlay(!options.overlay.empty() ? options.overlay : session_.overlay, "--overlay");
  overlay.wireframe = session_.wireframe;
  overlay.landmarks = session_.landmarks;
  overlay.isolines = session_.isolines;
  viewport_.side_by_side() = session_.side_by_side;
  morph_.mirror() = session_.mirror;
  const std::string expressions =
      !options.expressions.empty() ? options.expressions : session_.expressions;
  if (!expressions.empty()) load_expressions(expressions);
  last_saved_session_ = session_json(snapshot());
  last_autosave_ = std::chrono::steady_clock::now();
  if (!session_error.empty()) set_status(session_error, true);
}

StudioApp::~StudioApp() {
  if (document_) document_->job().stop();
  save_session_now();
}

void StudioApp::set_status(const std::string& text, bool error) { status_.set(text, error); }

void StudioApp::remember(const std::string& path, RecentKind kind) {
  add_recent(session_, path, kind);
}

void StudioApp::install_rig(Rig rig, const std::string& source) {
  std::string metric_path = document_ ? document_->metric_path() : initial_metric_path_;
  LearnedMetric metric;
  if (metric_path.empty()) {
    metric = default_metric();
  } else {
    try {
      metric = blendmetric::load_metric(metric_path);
      check_metric_matches(metric, rig, metric_path);
    } catch (const std::exception& e) {
      set_status(std::string(e.what()) + "; using the shipped default metric", true);
      metric_path.clear();
      metric = default_metric();
    }
  }
  // The old document (its job, views and distances with it) goes once the new one stands.
  document_ = std::make_unique<RigDocument>(std::move(rig), source, metric, metric_path);
}

void StudioApp::open_rig(const std::string& path, const std::vector<double>& identity) {
  try {
    if (is_obj(path) && identity.empty()) {  // with one, load_rig refuses it as it should
      // An OBJ of its own: its mesh as the neutral of a rig without targets.
      Rig rig;
      rig.name = fs::path(path).stem().string();
      rig.neutral = read_mesh(path);
      rig.deltas.resize(3 * rig.neutral.num_vertices(), 0);
      install_rig(std::move(rig), path);
    } else {
      RigLoadOptions load;
      load.identity = identity;
      install_rig(load_rig(path, load), path);
    }
    session_.rig = session_path_of(path);
    session_.identity = identity;
    remember(path, RecentKind::kRig);
    const Rig& rig = document_->rig();
    set_status("opened " + path + (identity.empty() ? "" : " as " + rig.name) +
                   (rig.num_targets() == 0 ? " as a rig without targets" : "") + ": " +
                   std::to_string(rig.num_targets()) + " targets, " +
                   std::to_string(rig.num_vertices()) + " vertices",
               false);
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::load_reference_face(const std::string& path) {
  try {
    const Mesh mesh = read_mesh(path);
    const Rig& rig = document_->rig();
    if (mesh.num_vertices() != rig.num_vertices()) {
      throw InputError(path + ": " + std::to_string(mesh.num_vertices()) +
                       " vertices, but the rig has " + std::to_string(rig.num_vertices()) +
                       ": not a face of this rig (open it as a rig with File > Open)");
    }
    document_->set_reference_face(mesh.vertices, fs::path(path).filename().string(), path);
    session_.reference_file = session_path_of(path);
    remember(path, RecentKind::kReferenceFace);
    set_status("reference face " + path, false);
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
    } else if (is_obj(path) && document_ &&
               read_mesh(path).num_vertices() == document_->rig().num_vertices()) {
      load_reference_face(path);
    } else {
      open_rig(path);  // a rig folder, rig.json, ICT folder, or an OBJ of another topology
    }
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::open_recent(const RecentFile& file) {
  switch (file.kind) {
    case RecentKind::kByPath:
      open(file.path);
      break;
    case RecentKind::kRig:
      open_rig(file.path);
      break;
    case RecentKind::kReferenceFace:
      load_reference_face(file.path);
      break;
    case RecentKind::kExpressions:
      load_expressions(file.path);
      break;
    case RecentKind::kMetric:
      load_metric(file.path);
      break;
  }
}

void StudioApp::load_metric(const std::string& path) {
  try {
    document_->load_metric(path);
    if (document_->expressions().set.size() > 0) compute_matrices();
    if (!path.empty()) remember(path, RecentKind::kMetric);
    set_status("metric: " + document_->metric_label(), false);
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::load_expressions(const std::string& path) {
  try {
    ExpressionSet set = read_expression_set(path, document_->rig());
    document_->set_expressions(std::move(set), path);
    session_.expressions = session_path_of(path);
    remember(path, RecentKind::kExpressions);
    set_status("expressions " + path + ": " + std::to_string(document_->expressions().set.size()),
               false);
    compute_matrices();
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::compute_matrices() {
  document_->compute_matrices(matrix_.clusters_k(),
                              [this](const std::string& text) { set_status(text, false); });
}

void StudioApp::pin_reference() { document_->pin_current(); }

void StudioApp::set_reference_expression(int row) { document_->set_reference_expression(row); }

void StudioApp::load_pair(int reference_row, int other_row) {
  document_->load_pair(reference_row, other_row);
}

void StudioApp::start_judging(const std::string& triplets_file, const std::string& responses_file,
                              int random_count) {
  judge_.start(*document_, triplets_file, responses_file, random_count, *requests_);
}

void StudioApp::judge(char choice) { judge_.answer(*document_, choice, *requests_); }

void StudioApp::fit_to_reference() { distances_.fit().start(*document_, *requests_); }

void StudioApp::show_geometric_fit(bool geometric) {
  distances_.fit().show_geometric(*document_, geometric);
}

void StudioApp::save_mix_as_expression(const std::string& id, const std::string& file) {
  try {
    if (id.empty()) throw InputError("save mix: give the expression an id");
    // Appends, keeping every byte of the file (its other columns, its number format).
    append_expression(file, document_->rig(), id, document_->editor().effective());
    set_status("saved '" + id + "' to " + file, false);
    if (file == document_->expressions().path) load_expressions(file);
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

Session StudioApp::snapshot() const {
  const RigDocument& doc = *document_;
  Session s = session_;
  s.rig = session_path_of(doc.source());
  s.weights = weights_to_map(doc.rig(), doc.editor().values());
  s.reference_weights = doc.reference_weights().size() > 0
                            ? weights_to_map(doc.rig(), doc.reference_weights())
                            : std::map<std::string, double>{};
  s.reference_file = session_path_of(doc.reference_file());
  s.metric = session_path_of(doc.metric_path());
  const OverlaySettings& overlay = viewport_.overlay();
  s.overlay = to_string(overlay.field);
  s.wireframe = overlay.wireframe;
  s.landmarks = overlay.landmarks;
  s.isolines = overlay.isolines;
  s.side_by_side = viewport_.side_by_side();
  s.mirror = morph_.mirror();
  s.locked.clear();
  s.ranges.clear();
  const TargetLimits& limits = doc.limits();
  for (int k = 0; k < doc.rig().num_targets(); ++k) {
    const std::string& name = doc.rig().target_names[static_cast<size_t>(k)];
    if (limits.locked(k)) s.locked.push_back(name);
    if (limits.limited(k)) s.ranges[name] = {limits.min(k), limits.max(k)};
  }
  return s;
}

void StudioApp::save_session_now() {
  if (session_path_.empty() || !document_) return;
  try {
    const Session s = snapshot();
    save_session(session_path_, s);
    last_saved_session_ = session_json(s);
  } catch (const std::exception& e) {
    set_status(std::string("session not saved: ") + e.what(), true);
  }
}

void StudioApp::wait_for_work() { document_->wait_for_work(); }

void StudioApp::export_mix(const std::string& path) {
  try {
    studio::export_mix(document_->rig(), document_->editor().effective(), path);
    set_status("exported the mix to " + path, false);
  } catch (const std::exception& e) {
    set_status(e.what(), true);
  }
}

// ---------------------------------------------------------------------------------------
// Frame

void StudioApp::frame() {
  widgets_.clear();
  {
    // Every panel draws this document; a request that replaces it waits for run() below.
    RigDocument& doc = *document_;
    doc.job().poll();
    if (!doc.job().error().empty()) set_status(doc.job().error(), true);
    doc.update();

    PanelContext ctx{*requests_, browser_, widgets_};
    const ImGuiIO& io = ImGui::GetIO();
    const float W = io.DisplaySize.x, H = io.DisplaySize.y;
    draw_menu_bar(doc);
    const float top = ImGui::GetFrameHeight();
    const float body = H - top - kStatusHeight;
    morph_.draw(doc, ctx, 0, top, kMorphWidth, body);
    viewport_.draw(doc, ctx, kMorphWidth, top, W - kMorphWidth - kInspectorWidth, body);
    draw_inspector(doc, ctx, W - kInspectorWidth, top, kInspectorWidth, body);
    status_.draw(H - kStatusHeight, W, kStatusHeight);
    judge_.draw_window(doc, ctx);
    browser_.draw(*requests_);
  }
  requests_->run();

  // Keyboard: undo/redo outside text fields.
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantTextInput) {
    WeightEditor& editor = document_->editor();
    const bool ctrl = io.KeyCtrl;
    if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Z), false))
      io.KeyShift ? editor.redo() : editor.undo();
    if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Y), false)) editor.redo();
  }

  // Autosave every 5 s when something changed.
  const auto now = std::chrono::steady_clock::now();
  if (!session_path_.empty() && now - last_autosave_ > std::chrono::seconds(5)) {
    last_autosave_ = now;
    if (session_json(snapshot()) != last_saved_session_) save_session_now();
  }
}

bool StudioApp::wants_frames() const { return document_->wants_frames(); }

void StudioApp::draw_menu_bar(RigDocument& doc) {
  if (!ImGui::BeginMainMenuBar()) return;
  WeightEditor& editor = doc.editor();
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...")) browser_.browse_to_open();
    if (ImGui::MenuItem("Sample face")) requests_->open_rig("sample-face");
    if (ImGui::BeginMenu("Recent", !session_.recent.empty())) {
      for (const RecentFile& r : session_.recent) {
        // Opened as it was the last time (an OBJ used as a reference face stays one).
        if (ImGui::MenuItem(r.path.c_str(), to_string(r.kind))) requests_->open_recent(r);
      }
      ImGui::EndMenu();
    }
    auto export_as = [this](const char* name) {
      browser_.browse_to_save("Export", name,
                              [this](const std::string& path) { export_mix(path); });
    };
    if (ImGui::MenuItem("Export mix as OBJ...")) export_as("mix.obj");
    if (ImGui::MenuItem("Export mix as glTF...")) export_as("mix.glb");
    if (ImGui::MenuItem("Save session")) save_session_now();
    if (ImGui::MenuItem("Quit")) quit_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, editor.can_undo())) editor.undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Y", false, editor.can_redo())) editor.redo();
    if (ImGui::MenuItem("Reset all weights")) editor.reset_all();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::MenuItem("Side by side with reference", nullptr, &viewport_.side_by_side());
    ImGui::MenuItem("Wireframe", nullptr, &viewport_.overlay().wireframe);
    ImGui::MenuItem("Landmarks", nullptr, &viewport_.overlay().landmarks);
    ImGui::MenuItem("One colour scale for both views", nullptr, &viewport_.overlay().shared_range);
    if (ImGui::MenuItem("Front view", "1")) viewport_.reset_camera(doc);
    if (ImGui::MenuItem("Side view", "3")) viewport_.side_camera();
    ImGui::MenuItem("Orthographic", "5", &viewport_.orthographic());
    ImGui::EndMenu();
  }
  const Rig& rig = doc.rig();
  ImGui::TextDisabled("  %s  |  %d targets, %s  |  metric %s", rig.name.c_str(), rig.num_targets(),
                      to_string(rig.constraint), doc.metric_label().c_str());
  ImGui::EndMainMenuBar();
}

void StudioApp::draw_inspector(RigDocument& doc, PanelContext& ctx, float x, float y, float w,
                               float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Inspector", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  BackgroundJob& job = doc.job();
  if (job.running()) {
    ImGui::ProgressBar(static_cast<float>(job.progress()), ImVec2(-70, 0), job.label().c_str());
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) job.cancel();
    widgets_.note_last_item("button:cancel");
  }
  const ImVec2 tab_row = ImGui::GetCursorScreenPos();
  if (ImGui::BeginTabBar("tabs")) {
    struct Tab {
      const char* name;
      std::function<void()> draw;
    } tabs[] = {{"Distances", [&] { distances_.draw(doc, ctx, viewport_.overlay()); }},
                {"Expressions", [&] { matrix_.draw(doc, ctx); }},
                {"Metric", [&] { metric_.draw(doc, ctx); }},
                {"Judge", [&] { judge_.draw_tab(doc, ctx); }}};
    // Tab rectangles as ImGui lays them out (label + frame padding, inner spacing between),
    // recorded for synthetic clicks: a closed tab leaves no item rectangle behind.
    const ImGuiStyle& style = ImGui::GetStyle();
    ImVec2 at = tab_row;
    for (const Tab& t : tabs) {
      const float tw = ImGui::CalcTextSize(t.name).x + 2 * style.FramePadding.x;
      widgets_.set(std::string("tab:") + t.name,
                   {at.x, at.y, at.x + tw, at.y + ImGui::GetFrameHeight()});
      at.x += tw + style.ItemInnerSpacing.x;
    }
    for (const Tab& t : tabs) {
      if (ImGui::BeginTabItem(t.name)) {
        t.draw();
        ImGui::EndTabItem();
      }
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
}

}  // namespace blendmetric::studio
