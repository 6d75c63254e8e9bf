#include "distances_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "file_browser.h"
#include "widget_rects.h"

namespace blendmetric::studio {

void DistancesPanel::draw(RigDocument& doc, PanelContext& ctx, OverlaySettings& overlay) {
  const ExpressionSet& set = doc.expressions().set;
  ImGui::Text("Reference: %s", doc.reference_label().c_str());
  if (ImGui::Button("Pin current")) doc.pin_current();
  ctx.widgets.note_last_item("button:pin");
  ImGui::SameLine();
  if (ImGui::Button("Neutral")) doc.set_reference_neutral();
  if (set.size() > 0) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##refexpr", "from expression set")) {
      for (int i = 0; i < set.size(); ++i) {
        if (ImGui::Selectable(set.ids[static_cast<size_t>(i)].c_str())) doc.set_reference_expression(i);
      }
      ImGui::EndCombo();
    }
  }
  ImGui::TextDisabled("or a face file (OBJ, the rig's topology):");
  if (ctx.browser.path_field("Load face", reference_file_field_)) ctx.app.open(reference_file_field_);
  ImGui::Separator();
  ImGui::TextWrapped("Perceptual metric: %s", doc.metric_label().c_str());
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
    const DistanceReadout& readout = doc.readout();
    line(readout.perceptual_pending ? "Perceptual (updating)" : "Perceptual", readout.perceptual, ("Eq. 6 with the loaded metric, " + doc.metric_label()).c_str());
    line("Euclidean (mean vertex distance)", readout.euclidean, "unit-box units, over the feature region");
    line("Parametric (|w - w_ref|)", readout.parametric, "n/a when the reference is a face file");
    ImGui::EndTable();
  }
  fit_.draw(doc, ctx, overlay);
  ImGui::Separator();
  ImGui::TextUnformatted("Which slider matters: dD/dw per target");
  if (doc.live().busy()) {
    ImGui::SameLine();
    ImGui::TextDisabled("(updating)");
  }
  const std::vector<double> sens = doc.live().sensitivities();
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
    ImGui::TextUnformatted(doc.rig().target_names[static_cast<size_t>(k)].c_str());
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

}  // namespace blendmetric::studio
