#include "blendmetric/studio/judge_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "blendmetric/io/input_error.h"
#include "blendmetric/studio/imgui_helpers.h"
#include "blendmetric/studio/widget_rects.h"

namespace blendmetric::studio {

const JudgeSession* JudgePanel::session(const RigDocument& doc) const {
  return session_document_ == doc.id() ? session_.get() : nullptr;
}

void JudgePanel::forget_other_document(const RigDocument& doc) {
  if (session_ && session_document_ != doc.id()) {
    session_.reset();
    for (auto& v : views_) v.reset();
  }
}

void JudgePanel::start(RigDocument& doc, const std::string& triplets_file,
                       const std::string& responses_file, int random_count, StudioCommands& app) {
  forget_other_document(doc);
  const ExpressionSet& set = doc.expressions().set;
  try {
    if (set.size() < 3)
      throw InputError("judge mode: load an expression set of at least 3 faces first");
    std::vector<Triplet> triplets;
    std::vector<std::string> ids;
    if (!triplets_file.empty()) {
      triplets = read_triplets(triplets_file, set, &ids);
    } else {
      std::mt19937 rng(
          static_cast<unsigned>(std::chrono::system_clock::now().time_since_epoch().count()));
      const int m = set.size();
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
                  static_cast<long long>(
                      std::chrono::system_clock::now().time_since_epoch().count() / 1000000));
    session_ = std::make_unique<JudgeSession>(set, triplets, ids, responses_file, "local", hit,
                                              static_cast<unsigned>(std::random_device{}()));
    session_document_ = doc.id();
    for (auto& v : views_) v = std::make_unique<FaceView>(doc.rig());
    trial_shown_index_ = -1;
    app.set_status("judging " + std::to_string(session_->total()) + " triplets; answers go to " +
                       responses_file,
                   false);
  } catch (const std::exception& e) {
    session_.reset();
    app.set_status(e.what(), true);
  }
}

void JudgePanel::answer(const RigDocument& doc, char choice, StudioCommands& app) {
  if (!session(doc) || !session_->current()) return;
  const double rt =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - trial_shown_)
          .count();
  try {
    session_->answer(choice, rt);
    if (!session_->current()) {
      app.set_status("judging finished (" + std::to_string(session_->answered()) +
                         " answered) -> " + session_->responses_path().string(),
                     false);
    }
  } catch (const std::exception& e) {
    app.set_status(e.what(), true);
  }
}

void JudgePanel::stop(StudioCommands& app) {
  if (!session_) return;
  app.set_status("judging stopped (" + std::to_string(session_->answered()) + " answered)", false);
  session_.reset();
}

void JudgePanel::draw_tab(RigDocument& doc, PanelContext& ctx) {
  ImGui::TextWrapped(
      "Run a triplet experiment here: which of two faces is more like the one in the middle? "
      "Each answer is appended to the responses file and flushed to disk before the next "
      "question.");
  if (doc.expressions().set.size() < 3) {
    ImGui::TextDisabled("Load an expression set in the Expressions tab first.");
    return;
  }
  ImGui::TextDisabled("triplets.csv (empty: random triplets of the set)");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##triplets", &triplets_);
  ImGui::SetNextItemWidth(120);
  ImGui::InputInt("random triplets", &random_count_);
  random_count_ = std::clamp(random_count_, 1, 10000);
  ImGui::TextDisabled("responses file");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##responses", &responses_);
  if (ImGui::Button("Start judging")) start(doc, triplets_, responses_, random_count_, ctx.app);
  ctx.widgets.note_last_item("button:judge");
  if (const JudgeSession* s = session(doc)) {
    ImGui::Text("%d of %d answered -> %s", s->answered(), s->total(), s->responses_path().c_str());
  }
}

void JudgePanel::draw_window(RigDocument& doc, PanelContext& ctx) {
  forget_other_document(doc);
  if (!session_ || !session_->current()) return;
  const JudgeTrial* t = session_->current();
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::Begin("Judge", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const int index = session_->answered();
  if (trial_shown_index_ != index) {
    const int rows[3] = {t->a, t->ref, t->c};
    for (int i = 0; i < 3; ++i) {
      views_[i]->set_positions(blend(doc.rig(), session_->set().weights.row(rows[i]).transpose()));
    }
    trial_shown_ = std::chrono::steady_clock::now();
    trial_shown_index_ = index;
  }
  ImGui::Text("Question %d of %d. Which face, A or C, is more similar to the one in the middle?",
              index + 1, session_->total());
  ImGui::TextDisabled("Keys: Left arrow or A for A, Right arrow or C for C.");
  const float side =
      std::min((ImGui::GetContentRegionAvail().x - 40) / 3, ImGui::GetContentRegionAvail().y - 80);
  const render::Camera& cam = doc.front_camera();
  const char* captions[3] = {"A", "reference", "C"};
  for (int i = 0; i < 3; ++i) {
    views_[i]->draw(static_cast<int>(side), static_cast<int>(side), cam, OverlaySettings{},
                    nullptr);
    if (i > 0) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::Image(as_texture(views_[i]->texture()), ImVec2(side, side), ImVec2(0, 1), ImVec2(1, 0));
    ImGui::TextUnformatted(captions[i]);
    ImGui::EndGroup();
  }
  if (ImGui::Button("A is more similar", ImVec2(side, 40))) answer(doc, 'a', ctx.app);
  ctx.widgets.note_last_item("button:judge-a");
  ImGui::SameLine(2 * side + 2 * ImGui::GetStyle().ItemSpacing.x +
                  ImGui::GetStyle().WindowPadding.x);
  if (ImGui::Button("C is more similar", ImVec2(side, 40))) answer(doc, 'c', ctx.app);
  ctx.widgets.note_last_item("button:judge-c");
  if (ImGui::Button("Stop")) stop(ctx.app);
  ctx.widgets.note_last_item("button:judge-stop");
  if (session_ && !io.WantTextInput) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow), false) ||
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_A), false)) {
      answer(doc, 'a', ctx.app);
    } else if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow), false) ||
               ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_C), false)) {
      answer(doc, 'c', ctx.app);
    }
  }
  ImGui::End();
}

}  // namespace blendmetric::studio
