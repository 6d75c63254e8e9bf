#include "blendmetric/studio/matrix_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "blendmetric/studio/file_browser.h"
#include "blendmetric/studio/imgui_helpers.h"
#include "blendmetric/studio/typical_scale.h"
#include "blendmetric/studio/widget_rects.h"

namespace blendmetric::studio {

unsigned MatrixPanel::thumbnail(const RigDocument& doc, int row) {
  if (thumbnail_mesh_of_ != doc.id()) {
    thumbnail_mesh_ = std::make_unique<render::MeshRenderer>();
    thumbnail_mesh_->set_mesh(doc.rig().neutral);
    thumbnail_mesh_of_ = doc.id();
  }
  if (thumbnails_of_ != doc.expressions_generation()) {
    thumbnails_.clear();
    thumbnails_of_ = doc.expressions_generation();
  }
  auto& t = thumbnails_[row];
  if (!t) {
    t = std::make_unique<render::RenderTarget>(4);
    thumbnail_mesh_->set_positions(
        blend(doc.rig(), doc.expressions().set.weights.row(row).transpose()));
    t->begin(96, 96, {0.16f, 0.16f, 0.18f, 1.0f});
    thumbnail_mesh_->draw(doc.front_camera(), 1.0f, render::DrawStyle{});
    t->resolve();
  }
  return t->texture();
}

void MatrixPanel::draw(RigDocument& doc, PanelContext& ctx) {
  if (ctx.browser.path_field("Load", expressions_field_))
    ctx.app.load_expressions(expressions_field_);
  const ExpressionMatrices& matrices = doc.expressions();
  const ExpressionSet& set = matrices.set;
  if (set.size() == 0) {
    ImGui::TextWrapped(
        "Load an expression set (id,<target weights> CSV, e.g. from `blendmetric select` or "
        "an experiment report's expressions.csv) to see its distance matrices.");
    return;
  }
  ImGui::Text("%s: %d expressions", std::filesystem::path(matrices.path).filename().c_str(),
              set.size());
  ImGui::RadioButton("Euclidean", &kind_, 0);
  ImGui::SameLine();
  ImGui::RadioButton("Parametric", &kind_, 1);
  ImGui::SameLine();
  ImGui::RadioButton("Perceptual", &kind_, 2);
  const Eigen::MatrixXd& D = kind_ == 0   ? matrices.euclidean
                             : kind_ == 1 ? matrices.parametric
                                          : matrices.perceptual;
  if (D.rows() != set.size()) {
    ImGui::TextDisabled(doc.job().running() ? "computing..." : "not computed");
    if (!doc.job().running() && ImGui::Button("Compute")) {
      StudioCommands& app = ctx.app;
      doc.compute_matrices(clusters_k_,
                           [&app](const std::string& text) { app.set_status(text, false); });
    }
    return;
  }
  const int m = set.size();
  // Axes: the ids (row ids left, column ids above; column numbers when an id is wider
  // than its cell, the rows then numbered too), and each expression's face, hovered for
  // a larger preview.
  const bool axis_faces = m <= 24;
  const float avail = ImGui::GetContentRegionAvail().x;
  bool ids_fit_columns = true;
  float id_w = 0;
  for (const std::string& id : set.ids) id_w = std::max(id_w, ImGui::CalcTextSize(id.c_str()).x);
  auto row_label = [&](int i) {
    return ids_fit_columns ? set.ids[static_cast<size_t>(i)]
                           : std::to_string(i + 1) + " " + set.ids[static_cast<size_t>(i)];
  };
  const float label_h = ImGui::GetTextLineHeight() + 2;
  float label_w = std::min(id_w, 0.25f * avail) + 6;
  float thumb = axis_faces ? std::min(48.0f, std::min(avail - label_w - 52, 330.0f) / m) : 0.0f;
  float side = std::min(avail - label_w - thumb - 4, 330.0f);
  if (id_w > side / m - 2) {
    ids_fit_columns = false;
    label_w = std::min(ImGui::CalcTextSize(row_label(m - 1).c_str()).x, 0.3f * avail) + 6;
    thumb = axis_faces ? std::min(48.0f, std::min(avail - label_w - 52, 330.0f) / m) : 0.0f;
    side = std::min(avail - label_w - thumb - 4, 330.0f);
  }
  const float cell = side / m;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 grid(origin.x + label_w + thumb + 2, origin.y + label_h + thumb + 2);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 text_colour = ImGui::GetColorU32(ImGuiCol_Text);
  const double dmax = std::max(D.maxCoeff(), 1e-12);
  int preview = -1;  // the axis face under the mouse
  auto axis_face = [&](int i, ImVec2 a) {
    const ImVec2 b(a.x + thumb, a.y + thumb);
    dl->AddImage(as_texture(thumbnail(doc, i)), a, b, ImVec2(0, 1), ImVec2(1, 0));
    if (ImGui::IsWindowHovered() && ImGui::IsMouseHoveringRect(a, b)) preview = i;
  };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const ImVec2 a(grid.x + j * cell, grid.y + i * cell);
      dl->AddRectFilled(a, ImVec2(a.x + cell, a.y + cell), rgb(viridis(D(i, j) / dmax)));
    }
    const float ry = grid.y + i * cell, cx = grid.x + i * cell;
    dl->PushClipRect(ImVec2(origin.x, ry), ImVec2(origin.x + label_w - 2, ry + cell), true);
    dl->AddText(ImVec2(origin.x, ry + 0.5f * (cell - ImGui::GetTextLineHeight())), text_colour,
                row_label(i).c_str());
    dl->PopClipRect();
    const std::string column =
        ids_fit_columns ? set.ids[static_cast<size_t>(i)] : std::to_string(i + 1);
    dl->PushClipRect(ImVec2(cx, origin.y), ImVec2(cx + cell, origin.y + label_h), true);
    dl->AddText(ImVec2(cx + 1, origin.y), text_colour, column.c_str());
    dl->PopClipRect();
    if (axis_faces) {
      axis_face(i, ImVec2(origin.x + label_w, ry));
      axis_face(i, ImVec2(cx, origin.y + label_h));
    }
  }
  if (preview >= 0) {
    ImGui::BeginTooltip();
    ImGui::TextUnformatted(set.ids[static_cast<size_t>(preview)].c_str());
    ImGui::Image(as_texture(thumbnail(doc, preview)), ImVec2(160, 160), ImVec2(0, 1), ImVec2(1, 0));
    ImGui::EndTooltip();
  }
  ImGui::SetCursorScreenPos(grid);
  ImGui::InvisibleButton("matrix", ImVec2(side, side));
  ctx.widgets.set("matrix", {grid.x, grid.y, grid.x + side, grid.y + side});
  if (ImGui::IsItemHovered()) {
    const ImVec2 mp = ImGui::GetIO().MousePos;
    const int j = std::clamp(static_cast<int>((mp.x - grid.x) / cell), 0, m - 1);
    const int i = std::clamp(static_cast<int>((mp.y - grid.y) / cell), 0, m - 1);
    ImGui::BeginTooltip();
    const Measure measure = kind_ == 0   ? Measure::kEuclidean
                            : kind_ == 1 ? Measure::kParametric
                                         : Measure::kPerceptual;
    ImGui::Text("reference %s, other %s: %s", set.ids[static_cast<size_t>(i)].c_str(),
                set.ids[static_cast<size_t>(j)].c_str(),
                distance_text(D(i, j), doc.typical(), measure).c_str());
    ImGui::Image(as_texture(thumbnail(doc, i)), ImVec2(96, 96), ImVec2(0, 1), ImVec2(1, 0));
    ImGui::SameLine();
    ImGui::Image(as_texture(thumbnail(doc, j)), ImVec2(96, 96), ImVec2(0, 1), ImVec2(1, 0));
    ImGui::TextDisabled("click: load the pair into the two views");
    ImGui::EndTooltip();
    if (ImGui::IsItemClicked()) doc.load_pair(i, j);
  }
  ImGui::TextDisabled("rows: reference, columns: other; 0 to %.4g", dmax);

  // Perceptual pruning (paper 5.1): which expressions a threshold would keep.
  ImGui::SetNextItemWidth(120);
  float t = static_cast<float>(prune_threshold_);
  if (ImGui::DragFloat("prune threshold", &t, 0.001f * static_cast<float>(dmax), 0.0f,
                       static_cast<float>(dmax), "%.4g")) {
    prune_threshold_ = std::max(0.0f, t);
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "keep a small subset so every removed face is within T of a kept one (perceptual matrix)");
  prune_.reset();
  if (prune_threshold_ > 0 && matrices.perceptual.rows() == m) {
    const Eigen::MatrixXd sym = 0.5 * (matrices.perceptual + matrices.perceptual.transpose());
    prune_ = prune_by_threshold(sym, prune_threshold_);
    const PruneSummary& p = *prune_;
    ImGui::SameLine();
    ImGui::Text("keeps %zu of %d", p.kept.size(), m);
    std::string kept;
    for (int i : p.kept) kept += (kept.empty() ? "" : ", ") + set.ids[static_cast<size_t>(i)];
    ImGui::TextWrapped("kept: %s", kept.c_str());
    // Removed expressions get a red cross over their row and column on the matrix.
    for (int i = 0; i < m; ++i) {
      if (p.representative[static_cast<size_t>(i)] == i) continue;
      const ImVec2 a(grid.x + i * cell, grid.y + i * cell);
      dl->AddLine(ImVec2(grid.x, a.y + cell / 2), ImVec2(grid.x + side, a.y + cell / 2),
                  IM_COL32(230, 60, 50, 150), 1.5f);
      dl->AddLine(ImVec2(a.x + cell / 2, grid.y), ImVec2(a.x + cell / 2, grid.y + side),
                  IM_COL32(230, 60, 50, 150), 1.5f);
    }
    if (ImGui::IsItemHovered()) {
      std::string removed;
      for (int i = 0; i < m; ++i) {
        if (p.representative[static_cast<size_t>(i)] != i) {
          removed += set.ids[static_cast<size_t>(i)] + " -> " +
                     set.ids[static_cast<size_t>(p.representative[static_cast<size_t>(i)])] + "\n";
        }
      }
      ImGui::SetTooltip("removed (-> kept representative):\n%s", removed.c_str());
    }
  }

  if (matrices.mds.rows() == m) {
    ImGui::Separator();
    ImGui::Text("MDS of the perceptual matrix, k-means clusters");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    if (ImGui::SliderInt("k", &clusters_k_, 2, 8)) doc.recluster(clusters_k_);
    const float sw = ImGui::GetContentRegionAvail().x,
                sh = std::min(220.0f, ImGui::GetContentRegionAvail().y - 4);
    if (sh > 40) {
      const ImVec2 s0 = ImGui::GetCursorScreenPos();
      dl->AddRectFilled(s0, ImVec2(s0.x + sw, s0.y + sh), IM_COL32(30, 30, 34, 255));
      const Eigen::Vector2d lo = matrices.mds.colwise().minCoeff(),
                            hi = matrices.mds.colwise().maxCoeff();
      const Eigen::Vector2d span = (hi - lo).cwiseMax(1e-12);
      static const ImU32 palette[] = {IM_COL32(230, 159, 0, 255),   IM_COL32(86, 180, 233, 255),
                                      IM_COL32(0, 158, 115, 255),   IM_COL32(240, 228, 66, 255),
                                      IM_COL32(0, 114, 178, 255),   IM_COL32(213, 94, 0, 255),
                                      IM_COL32(204, 121, 167, 255), IM_COL32(200, 200, 200, 255)};
      int hovered = -1;
      for (int i = 0; i < m; ++i) {
        const float px =
            s0.x + 10 + static_cast<float>((matrices.mds(i, 0) - lo[0]) / span[0]) * (sw - 20);
        const float py =
            s0.y + 10 + static_cast<float>((matrices.mds(i, 1) - lo[1]) / span[1]) * (sh - 20);
        const int c = matrices.clusters.empty() ? 7 : matrices.clusters[static_cast<size_t>(i)] % 8;
        dl->AddCircleFilled(ImVec2(px, py), 4, palette[c]);
        const ImVec2 mp = ImGui::GetIO().MousePos;
        if (std::abs(mp.x - px) < 5 && std::abs(mp.y - py) < 5) hovered = i;
      }
      ImGui::InvisibleButton("mds", ImVec2(sw, sh));
      if (hovered >= 0 && ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::Text(
            "%s (cluster %d)", set.ids[static_cast<size_t>(hovered)].c_str(),
            matrices.clusters.empty() ? 0 : matrices.clusters[static_cast<size_t>(hovered)] + 1);
        ImGui::Image(as_texture(thumbnail(doc, hovered)), ImVec2(96, 96), ImVec2(0, 1),
                     ImVec2(1, 0));
        ImGui::EndTooltip();
        if (ImGui::IsItemClicked()) doc.editor().set_all(set.weights.row(hovered).transpose());
      }
    }
  }
}

}  // namespace blendmetric::studio
