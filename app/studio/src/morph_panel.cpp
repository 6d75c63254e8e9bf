#include "blendmetric/studio/morph_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "blendmetric/studio/imgui_helpers.h"
#include "blendmetric/studio/widget_rects.h"

namespace blendmetric::studio {

void MorphPanel::draw(RigDocument& doc, PanelContext& ctx, float x, float y, float w, float h) {
  const Rig& rig = doc.rig();
  WeightEditor& editor = doc.editor();
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Morph targets", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (filter_document_ != doc.id()) filter_.clear();  // a filter typed on another rig
  filter_document_ = doc.id();
  ImGui::SetNextItemWidth(-1);
  ImGui::PushID(static_cast<int>(
      doc.id()));  // a field being typed in on the old rig keeps its text: a new field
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
  ctx.widgets.note_last_item("checkbox:mirror");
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
  const bool flat =
      std::all_of(groups.begin(), groups.end(), [](const auto& g) { return g.second.size() == 1; });

  ImGui::BeginChild("sliders");
  const ImGuiIO& io = ImGui::GetIO();
  TargetLimits& limits = doc.limits();
  const ImVec4 lock_colour(0.25f, 0.45f, 0.85f, 1);
  auto row = [&](int k) {
    const std::string& name = rig.target_names[static_cast<size_t>(k)];
    ImGui::PushID(k);
    bool muted = editor.muted(k), solo = editor.solo(k);
    ImGui::PushStyleColor(ImGuiCol_Button, muted ? ImVec4(0.7f, 0.3f, 0.2f, 1)
                                                 : ImGui::GetStyle().Colors[ImGuiCol_Button]);
    if (ImGui::SmallButton("M")) editor.set_muted(k, !muted);
    ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("mute");
    ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Button, solo ? ImVec4(0.8f, 0.65f, 0.1f, 1)
                                                : ImGui::GetStyle().Colors[ImGuiCol_Button]);
    if (ImGui::SmallButton("S")) editor.set_solo(k, !solo);
    ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("solo");
    ImGui::SameLine();
    const bool locked = limits.locked(k);
    ImGui::PushStyleColor(ImGuiCol_Button,
                          locked ? lock_colour : ImGui::GetStyle().Colors[ImGuiCol_Button]);
    if (ImGui::SmallButton("L")) limits.set_locked(k, !locked);
    ImGui::PopStyleColor();
    ctx.widgets.note_last_item("lock:" + name);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(locked ? "locked: the fit keeps this value (click to unlock)"
                               : "lock: the fit keeps this value");
    ImGui::SameLine();
    const float before = static_cast<float>(values[k]);
    float v = before;
    const float slider_w = ImGui::GetContentRegionAvail().x - 62;
    ImGui::SetNextItemWidth(slider_w);
    std::string format = name + " %.3f";
    if (limits.limited(k))
      format += format_number(" [%.2f", limits.min(k)) + format_number("-%.2f]", limits.max(k));
    ImGui::BeginDisabled(locked);
    bool changed = ImGui::SliderFloat("##w", &v, 0.0f, 1.0f, format.c_str());
    ImGui::EndDisabled();
    ctx.widgets.note_last_item("slider:" + name);
    // Shift: 10x finer, from where the slider was, whatever the absolute mouse position.
    // Once a drag has gone fine it stays relative to the pointer's moves, so releasing
    // Shift mid-drag goes on at full speed from the value reached instead of jumping to
    // the pointer.
    if (ImGui::IsItemActive() && (io.KeyShift || relative_drag_ == k)) {
      relative_drag_ = k;
      const float speed = io.KeyShift ? 0.1f : 1.0f;
      v = std::clamp(before + speed * io.MouseDelta.x / std::max(slider_w, 1.0f), 0.0f, 1.0f);
      changed = v != before;
    }
    if (ImGui::IsItemActivated()) editor.begin_edit();
    if (changed) editor.set(k, v, mirror_, false);
    if (ImGui::IsItemDeactivated()) {
      editor.end_edit();  // one step, or none if nothing changed
      if (relative_drag_ == k) relative_drag_ = -1;
    }
    if (ImGui::BeginPopupContextItem("limits")) {
      ImGui::TextUnformatted(name.c_str());
      bool lock = limits.locked(k);
      if (ImGui::Checkbox("lock (the fit keeps this value)", &lock)) limits.set_locked(k, lock);
      float r[2] = {static_cast<float>(limits.min(k)), static_cast<float>(limits.max(k))};
      ImGui::SetNextItemWidth(200);
      if (ImGui::DragFloatRange2("fit range", &r[0], &r[1], 0.005f, 0.0f, 1.0f, "min %.2f",
                                 "max %.2f")) {
        limits.set_range(k, r[0], r[1]);
      }
      if (ImGui::Button("full range")) limits.set_range(k, 0, 1);
      ImGui::EndPopup();
    }
    if (ImGui::IsItemHovered()) {
      const double sk = sens[static_cast<size_t>(k)];
      const auto typical = doc.typical();  // a full slider's worth, in typical targets
      const std::string ratio = typical && typical->median_perceptual > 0
                                    ? format_number(" (%.2gx a typical target per full slider)",
                                                    sk / typical->median_perceptual)
                                    : "";
      ImGui::SetTooltip(
          "%s\nCtrl+click to type a value, Shift+drag for 10x finer; the x resets it.\n"
          "Right-click: lock it or limit the fit's range.\nSensitivity dD/dw: %s",
          name.c_str(),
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
      dl->AddRectFilled(ImVec2(p.x, p.y + bar_h * (1 - f)), ImVec2(p.x + bar_w, p.y + bar_h),
                        rgb(viridis(f)));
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
    // A new filter opens every group it matches in; otherwise a group keeps its state.
    const bool new_filter = filter_ != shown_filter_;
    shown_filter_ = filter_;
    for (const auto& g : order) {
      const std::vector<int>& members = groups[g];
      if (new_filter && !filter_.empty()) {
        ImGui::SetNextItemOpen(true, ImGuiCond_Always);
      } else {
        ImGui::SetNextItemOpen(order.size() <= 3, ImGuiCond_Appearing);
      }
      const int n_locked = static_cast<int>(
          std::count_if(members.begin(), members.end(), [&](int k) { return limits.locked(k); }));
      std::string header = g + " (" + std::to_string(members.size()) + ")";
      if (n_locked > 0) header += ", " + std::to_string(n_locked) + " locked";
      const bool open = ImGui::CollapsingHeader((header + "###" + g).c_str(),
                                                ImGuiTreeNodeFlags_AllowItemOverlap);
      // The group's lock: holds every target of it (or frees them when all are held).
      ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 56);
      ImGui::PushID(g.c_str());
      const bool all = n_locked == static_cast<int>(members.size());
      ImGui::PushStyleColor(ImGuiCol_Button,
                            all ? lock_colour : ImGui::GetStyle().Colors[ImGuiCol_Button]);
      if (ImGui::SmallButton(all ? "unlock" : "lock")) {
        for (int k : members) limits.set_locked(k, !all);
      }
      ImGui::PopStyleColor();
      ctx.widgets.note_last_item("lock-group:" + g);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("lock every %s target: the fit keeps them as they are", g.c_str());
      ImGui::PopID();
      if (open) {
        for (int k : members) row(k);
      }
    }
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Save current mix as expression");
  ImGui::SetNextItemWidth(100);
  ImGui::InputText("id", &mix_id_);
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##mixfile", "expressions.csv", &mix_file_);
  if (ImGui::Button("Save mix"))
    ctx.app.save_mix_as_expression(mix_id_, mix_file_.empty() ? "expressions.csv" : mix_file_);
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace blendmetric::studio
