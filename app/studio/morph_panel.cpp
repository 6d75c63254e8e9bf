#include "morph_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "imgui_helpers.h"
#include "widget_rects.h"

namespace blendmetric::studio {

void MorphPanel::draw(RigDocument& doc, PanelContext& ctx, float x, float y, float w, float h) {
  const Rig& rig = doc.rig();
  WeightEditor& editor = doc.editor();
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Morph targets", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (filter_document_ != doc.id()) filter_.clear();  // a filter typed on another rig
  filter_document_ = doc.id();
  ImGui::SetNextItemWidth(-1);
  ImGui::PushID(static_cast<int>(doc.id()));  // a field being typed in on the old rig keeps its text: a new field
  ImGui::InputTextWithHint("##filter", "filter by name", &filter_);
  ImGui::PopID();
  ctx.widgets.note_last_item("field:filter");
  if (ImGui::Button("Reset all")) editor.reset_all();
  ImGui::SameLine();
  ImGui::BeginDisabled(!editor.can_undo());
  if (ImGui::Button("Undo")) editor.undo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!editor.can_redo());
  if (ImGui::Button("Redo")) editor.redo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::Checkbox("Mirror L/R", &mirror_);
  const Eigen::VectorXd& values = editor.values();
  if (rig.constraint == WeightConstraint::kSimplex) {
    ImGui::TextDisabled("simplex: weights sum to %.3f of 1", values.sum());
  } else {
    ImGui::TextDisabled("box: each weight in [0, 1]");
  }
  const std::vector<double> sens = doc.live().sensitivities();
  double max_sens = 0;
  for (double s : sens) {
    if (std::isfinite(s)) max_sens = std::max(max_sens, std::abs(s));
  }
  ImGui::Separator();

  // Groups by name prefix, in first-appearance order; flat when every group is one target.
  std::vector<std::string> order;
  std::map<std::string, std::vector<int>> groups;
  for (int k = 0; k < rig.num_targets(); ++k) {
    const std::string& n = rig.target_names[static_cast<size_t>(k)];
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
    const std::string& name = rig.target_names[static_cast<size_t>(k)];
    ImGui::PushID(k);
    bool muted = editor.muted(k), solo = editor.solo(k);
    ImGui::PushStyleColor(ImGuiCol_Button, muted ? ImVec4(0.7f, 0.3f, 0.2f, 1) : ImGui::GetStyle().Colors[ImGuiCol_Button]);
    if (ImGui::SmallButton("M")) editor.set_muted(k, !muted);
    ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("mute");
    ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Button, solo ? ImVec4(0.8f, 0.65f, 0.1f, 1) : ImGui::GetStyle().Colors[ImGuiCol_Button]);
    if (ImGui::SmallButton("S")) editor.set_solo(k, !solo);
    ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("solo");
    ImGui::SameLine();
    float v = static_cast<float>(values[k]);
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 62);
    const bool changed = ImGui::SliderFloat("##w", &v, 0.0f, 1.0f, (name + " %.3f").c_str());
    ctx.widgets.note_last_item("slider:" + name);
    if (ImGui::IsItemActivated()) editor.begin_edit();
    if (changed) editor.set(k, v, mirror_, false);
    if (ImGui::IsItemDeactivated()) editor.end_edit();  // one step, or none if nothing changed
    if (ImGui::IsItemHovered()) {
      const double sk = sens[static_cast<size_t>(k)];
      const auto typical = doc.typical();  // a full slider's worth, in typical targets
      const std::string ratio = typical && typical->median_perceptual > 0
                                    ? format_number(" (%.2gx a typical target per full slider)", sk / typical->median_perceptual)
                                    : "";
      ImGui::SetTooltip("%s\nCtrl+click to type a value; the x resets it.\nSensitivity dD/dw: %s", name.c_str(),
                        std::isfinite(sk) ? (format_number("%.4f", sk) + ratio).c_str() : "computing");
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
    if (ImGui::SmallButton("x")) editor.reset(k);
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
  if (ImGui::Button("Save mix")) ctx.app.save_mix_as_expression(mix_id_, mix_file_.empty() ? "expressions.csv" : mix_file_);
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace blendmetric::studio
