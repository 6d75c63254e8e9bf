#include "blendmetric/studio/metric_panel.h"

#include <imgui.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "blendmetric/io/embedded_assets.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/studio/file_browser.h"
#include "blendmetric/studio/imgui_helpers.h"
#include "blendmetric/studio/widget_rects.h"

namespace fs = std::filesystem;

namespace blendmetric::studio {

void MetricPanel::draw(const RigDocument& doc, PanelContext& ctx) {
  const LearnedMetric& m = doc.metric();
  const std::string& metric_path = doc.metric_path();
  ImGui::TextWrapped("%s", doc.metric_label().c_str());
  ImGui::TextDisabled("%s", metric_path.empty()
                                ? "shipped default (assets/metrics/ict-panels-v4.json)"
                                : metric_path.c_str());
  if (ImGui::BeginTable("prov", 2, ImGuiTableFlags_BordersInnerH)) {
    ImGui::TableSetupColumn("key", ImGuiTableColumnFlags_WidthStretch, 0.42f);
    ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 0.58f);
    // Keys wrap too (accuracy names run long: "euclidean_heldout_expressions_<panel>"),
    // at their underscores, so none is cut at the column's edge.
    auto kv = [](const char* k, const std::string& v) {
      std::string key = k;
      std::replace(key.begin(), key.end(), '_', ' ');
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
      ImGui::TextWrapped("%s", key.c_str());
      ImGui::PopStyleColor();
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", v.empty() ? "-" : v.c_str());
    };
    kv("observers", m.observers);
    kv("face", m.face);
    kv("protocol", m.protocol);
    kv("created", m.created);
    kv("training triplets", std::to_string(m.training.tuples));
    for (const auto& [name, acc] : m.accuracy) kv(name.c_str(), format_number("%.1f%%", 100 * acc));
    ImGui::EndTable();
  }
  if (ctx.browser.path_field("Load metric", metric_field_)) ctx.app.load_metric(metric_field_);
  if (!metric_path.empty() && ImGui::Button("Back to the shipped default")) ctx.app.load_metric("");
  ImGui::Separator();
  // Only the features the metric uses: a zero weight is a feature it ignores.
  std::vector<int> order;
  for (int j = 0; j < m.num_features(); ++j) {
    if (m.weights[j] != 0) order.push_back(j);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return m.weights[a] > m.weights[b]; });
  const size_t shown = std::min<size_t>(20, order.size());
  ImGui::Text("Feature weights: %zu of %d non-zero%s", order.size(), m.num_features(),
              shown < order.size() ? (", top " + std::to_string(shown) + " shown").c_str() : "");
  const double wmax = std::max(m.weights.maxCoeff(), 1e-12);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  // The bars start after the widest name shown (region names run long), so no name is
  // cut; at most 60% of the panel, where a longer name wraps onto its own line instead.
  float name_w = 0;
  for (size_t r = 0; r < shown; ++r)
    name_w = std::max(
        name_w, ImGui::CalcTextSize(m.feature_names[static_cast<size_t>(order[r])].c_str()).x);
  const float column =
      std::min(name_w + ImGui::GetStyle().ItemSpacing.x, 0.6f * ImGui::GetContentRegionAvail().x);
  for (size_t r = 0; r < shown; ++r) {
    const int j = order[r];
    const std::string& name = m.feature_names[static_cast<size_t>(j)];
    ImGui::TextUnformatted(name.c_str());
    ctx.widgets.note_last_item("feature-name:" + name);
    if (ImGui::GetItemRectSize().x + ImGui::GetStyle().ItemSpacing.x <= column)
      ImGui::SameLine(ImGui::GetCursorStartPos().x + column);
    else
      ImGui::SetCursorPosX(ImGui::GetCursorStartPos().x + column);
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float bw = std::max(0.0f, ImGui::GetContentRegionAvail().x - 60) *
                     static_cast<float>(m.weights[j] / wmax);
    dl->AddRectFilled(p, ImVec2(p.x + bw, p.y + ImGui::GetTextLineHeight()),
                      rgb(viridis(m.weights[j] / wmax)));
    ImGui::Dummy(ImVec2(std::max(bw, 1.0f), ImGui::GetTextLineHeight()));
    ctx.widgets.note_last_item("feature-bar:" + name);
    ImGui::SameLine();
    ImGui::Text("%.3g", m.weights[j]);
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Quality report of its training labels");
  const fs::path quality =
      metric_path.empty() ? fs::path() : fs::path(metric_path).parent_path() / "quality.json";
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
  } else if (metric_path.empty()) {
    if (const std::string* q = find_embedded_asset("metrics/ict-panels-v4.quality.txt")) text = q;
  }
  if (text) {
    // At least 12 lines high (the tab scrolls to it), long lines wrapped to the panel.
    const float lines = 12 * ImGui::GetTextLineHeightWithSpacing();
    ImGui::BeginChild("quality", ImVec2(0, std::max(ImGui::GetContentRegionAvail().y, lines)),
                      true);
    ImGui::PushTextWrapPos(0);
    ImGui::TextUnformatted(text->c_str());
    ImGui::PopTextWrapPos();
    ImGui::EndChild();
  } else {
    ImGui::TextDisabled(
        "none beside the metric (an experiment report keeps quality.json next to metric.json)");
  }
}

}  // namespace blendmetric::studio
