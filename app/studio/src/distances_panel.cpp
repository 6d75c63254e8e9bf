#include "blendmetric/studio/distances_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "blendmetric/studio/file_browser.h"
#include "blendmetric/studio/imgui_helpers.h"
#include "blendmetric/studio/typical_scale.h"
#include "blendmetric/studio/widget_rects.h"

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
        if (ImGui::Selectable(set.ids[static_cast<size_t>(i)].c_str()))
          doc.set_reference_expression(i);
      }
      ImGui::EndCombo();
    }
  }
  ImGui::TextDisabled("or a face file (OBJ, the rig's topology):");
  if (ctx.browser.path_field("Load face", reference_file_field_))
    ctx.app.open(reference_file_field_);
  ImGui::Separator();
  ImGui::TextWrapped("Perceptual metric: %s", doc.metric_label().c_str());
  // Each distance with what it means: its ratio to the rig's typical single-target one.
  const std::optional<TypicalDistances> typical = doc.typical();
  const std::string scale_help = typical_ratio_help(doc.rig().num_targets());
  const DistanceReadout& readout = doc.readout();
  shown_readout_.clear();
  auto line = [&](const char* name, double v, Measure measure, const std::string& help) {
    const std::string text = distance_text(v, typical, measure);
    shown_readout_.push_back(std::string(name) + " " + text);
    ImGui::TextUnformatted(name);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", help.c_str());
    ImGui::SameLine(90);
    if (std::isfinite(v)) {
      ImGui::TextUnformatted(text.c_str());
      if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("%s\n%s", scale_help.c_str(),
                          typical ? ("typical target: " +
                                     format_number("%.4g", typical_median(*typical, measure)))
                                        .c_str()
                                  : "(computing the typical distance)");
      }
    } else {
      ImGui::TextDisabled("n/a");
    }
  };
  line(readout.perceptual_pending ? "Perceptual (updating)" : "Perceptual", readout.perceptual,
       Measure::kPerceptual, "Eq. 6 with the loaded metric, " + doc.metric_label());
  line("Euclidean", readout.euclidean, Measure::kEuclidean,
       "mean vertex distance in unit-box units, over the feature region");
  line("Parametric", readout.parametric, Measure::kParametric,
       "|w - w_ref|, in weight units; n/a when the reference is a face file");
  if (!typical) ImGui::TextDisabled("(measuring the rig's typical target...)");
  fit_.draw(doc, ctx, overlay);
  ImGui::Separator();
  ImGui::TextUnformatted("Which slider matters: dD/dw per target");
  const double typical_perceptual = typical ? typical->median_perceptual : 0.0;
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "How much the perceptual distance changes per unit of each weight, shown as a full\n"
        "slider's worth of typical targets (1x: moving it 0 -> 1 changes the distance by\n"
        "as much as a typical target does).\n%s",
        scale_help.c_str());
  }
  if (doc.live().busy()) {
    ImGui::SameLine();
    ImGui::TextDisabled("(updating)");
  }
  const std::vector<double> sens = doc.live().sensitivities();
  std::vector<int> order(sens.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double sa =
        std::isfinite(sens[static_cast<size_t>(a)]) ? std::abs(sens[static_cast<size_t>(a)]) : -1;
    const double sb =
        std::isfinite(sens[static_cast<size_t>(b)]) ? std::abs(sens[static_cast<size_t>(b)]) : -1;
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
      ImGui::GetWindowDrawList()->AddRectFilled(
          p, ImVec2(p.x + bw * f, p.y + bh),
          s >= 0 ? IM_COL32(200, 90, 70, 255) : IM_COL32(70, 120, 200, 255));
    }
    ImGui::Dummy(ImVec2(bw, bh));
    ImGui::SameLine();
    if (std::isfinite(s)) {
      const std::string ratio =
          typical_perceptual > 0 ? format_number("%+.2gx", s / typical_perceptual) : "";
      ImGui::TextUnformatted(ratio.empty() ? format_number("%+.3f", s).c_str() : ratio.c_str());
      if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "dD/dw = %+.4g per unit weight%s", s,
            ratio.empty() ? "" : (": " + ratio + " a typical target per full slider").c_str());
      }
    } else {
      ImGui::TextDisabled("...");
    }
  }
  ImGui::EndChild();
}

}  // namespace blendmetric::studio
