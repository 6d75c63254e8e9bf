#include "blendmetric/studio/fit_panel.h"

#include <imgui.h>

#include <algorithm>
#include <memory>

#include "blendmetric/assistant/fit_reference.h"
#include "blendmetric/assistant/reference_fit.h"
#include "blendmetric/geometry/task_runner.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/studio/typical_scale.h"
#include "blendmetric/studio/widget_rects.h"

namespace blendmetric::studio {

const std::optional<FitResult>& FitPanel::result(const RigDocument& doc) const {
  static const std::optional<FitResult> none;
  return result_generation_ == doc.generation() ? result_ : none;
}

void FitPanel::start(RigDocument& doc, StudioCommands& app) {
  auto result = std::make_shared<FitResult>();
  const LearnedMetric metric = doc.metric();  // adapted to the rig
  const Rig& rig = doc.rig();
  const Positions reference = doc.live().reference_positions();
  const Eigen::VectorXd start = doc.editor().effective();
  const double alpha = alpha_;
  const std::string label = doc.reference_label();
  const TargetLimits& target_limits = doc.limits();
  // The fit works on the face as shown: a muted target (or one outside the solo) is
  // held at 0, and keeps its slider value for when it is shown again.
  std::vector<char> hidden(static_cast<size_t>(rig.num_targets()));
  for (int k = 0; k < rig.num_targets(); ++k) {
    hidden[static_cast<size_t>(k)] = doc.editor().hidden(k);
    if (hidden[static_cast<size_t>(k)])
      result->hidden.push_back(rig.target_names[static_cast<size_t>(k)]);
  }
  std::optional<WeightLimits> limits;
  if (target_limits.any() || !result->hidden.empty()) {
    limits = target_limits.for_fit(start);
    for (int k = 0; k < rig.num_targets(); ++k) {
      if (hidden[static_cast<size_t>(k)]) limits->lock(k, 0.0);
    }
    if (const std::string why = limits->invalid(rig); !why.empty()) {
      app.set_status("fit not started: " + why, true);
      return;
    }
  }
  for (int k = 0; k < rig.num_targets(); ++k) {
    if (hidden[static_cast<size_t>(k)]) continue;
    if (target_limits.locked(k)) {
      result->locked.push_back(rig.target_names[static_cast<size_t>(k)]);
    } else if (target_limits.limited(k)) {
      ++result->limited;
    }
  }
  const std::uint64_t generation = doc.generation();
  app.set_status("fitting to " + label + "...", false);
  doc.job().start(
      "fit to reference",
      [=, &rig](JobControl& control) {
        // The fit's evaluations and per-target differences use the cores (the same
        // results with any number of threads).
        FeatureOptions features = metric_feature_options(metric, {});
        features.threads = hardware_threads();
        const FitReference ref = reference_from_positions(rig, reference, features, label);
        // The one sequence `fit` runs too: the geometric answer, then Eq. 8 from it.
        ReferenceFitOptions o;
        o.alpha = alpha;
        o.initial_weights = start;
        o.limits = limits;
        o.cancel = &control.cancel;
        o.progress = [&control](const std::string&, double f) { control.progress = f; };
        const ReferenceFitSummary s = blendmetric::fit_to_reference(rig, ref, metric, features, o);
        if (!s.perceptual) return;  // cancelled before the perceptual stage
        result->has_geometric = s.geometric.has_value();
        if (s.geometric) result->geometric = *s.geometric;
        result->geometric_perceptual_distance = s.geometric_perceptual_distance;
        result->perceptual = *s.perceptual;
        result->report = s.brief_report();
      },
      // Runs from the document's job, so only while `doc` lives.
      [this, &doc, &app, result, generation] {
        if (doc.generation() != generation) {  // the reference or metric changed meanwhile
          app.set_status("fit discarded: the reference or metric changed while it ran", false);
          return;
        }
        result_ = *result;
        result_generation_ = generation;
        showing_geometric_ = false;
        doc.editor().show_weights(result->perceptual.weights);  // one undo step
        app.set_status(result->report, false);
      },
      [&app] { app.set_status("fit cancelled", false); });
}

void FitPanel::show_geometric(RigDocument& doc, bool geometric) {
  const std::optional<FitResult>& fit = result(doc);
  if (!fit) return;
  showing_geometric_ = geometric && fit->has_geometric;
  doc.editor().show_weights(showing_geometric_ ? fit->geometric.weights : fit->perceptual.weights);
}

void FitPanel::draw(RigDocument& doc, PanelContext& ctx, OverlaySettings& overlay) {
  ImGui::Separator();
  ImGui::BeginDisabled(doc.job().running());
  if (ImGui::Button("Fit to reference")) start(doc, ctx.app);
  ctx.widgets.note_last_item("button:fit");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    ImGui::SetTooltip(
        "Find the weights whose face is perceptually closest to the reference (Eq. 8),\n"
        "starting from the current sliders; the result is one undoable step.");
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  float alpha = static_cast<float>(alpha_);
  if (ImGui::DragFloat("L1 alpha", &alpha, 0.001f, 0.0f, 10.0f, "%.3f"))
    alpha_ = std::max(0.0f, alpha);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("alpha > 0 prefers fewer targets (sparse weights)");
  const std::optional<FitResult>& fit = result(doc);
  if (!fit) return;
  const FitResult& f = *fit;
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
    if (const std::optional<TypicalDistances> typical = doc.typical();
        typical && typical->median_perceptual > 0) {
      // What the distances mean: in typical single-target distances of the rig.
      row("x a typical target", f.perceptual.distance / typical->median_perceptual,
          f.geometric_perceptual_distance / typical->median_perceptual, "%.2gx");
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", typical_ratio_help(doc.rig().num_targets()).c_str());
    }
    row("vertex RMS", f.perceptual.vertex_rms, f.geometric.vertex_rms, "%.5f");
    row("non-zero weights", f.perceptual.nonzero, f.geometric.nonzero, "%.0f");
    row("seconds", f.perceptual.seconds, f.geometric.seconds, "%.3f");
    ImGui::EndTable();
  }
  ImGui::TextDisabled("before: %.5f; %d iterations, %s", f.perceptual.distance_before,
                      f.perceptual.iterations,
                      f.perceptual.converged ? "converged" : f.perceptual.message.c_str());
  auto names = [](const std::vector<std::string>& list) {
    std::string out;
    for (const std::string& name : list) out += (out.empty() ? "" : ", ") + name;
    return out;
  };
  if (!f.hidden.empty())
    ImGui::TextWrapped("muted or outside the solo (held at 0): %s", names(f.hidden).c_str());
  if (f.locked.empty() && f.limited == 0) {
    if (f.hidden.empty()) ImGui::TextDisabled("no locks: every target was fitted");
  } else {
    const std::string held = names(f.locked);
    ImGui::TextWrapped(
        "locked (kept as they were): %s%s", f.locked.empty() ? "none" : held.c_str(),
        f.limited > 0 ? ("; " + std::to_string(f.limited) + " more within their ranges").c_str()
                      : "");
  }
  bool geometric = showing_geometric_;
  if (ImGui::Checkbox("show the geometric fit", &geometric)) show_geometric(doc, geometric);
  ImGui::SameLine();
  if (ImGui::Button("difference overlay")) overlay.field = OverlayField::kDistance;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("per-vertex distance between the current face and the reference");
}

}  // namespace blendmetric::studio
