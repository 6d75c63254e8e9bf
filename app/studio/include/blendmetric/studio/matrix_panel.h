// The Inspector's Expressions tab: loads an expression set into the document and shows its
// distance matrices (Euclidean, parametric or perceptual) with face thumbnails on the
// axes, perceptual pruning on the matrix and the MDS map with k-means clusters. A cell
// click loads the pair into the two views; an MDS point click loads that face.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "blendmetric/assistant/expression_pruning.h"
#include "blendmetric/render/mesh_renderer.h"
#include "blendmetric/render/render_target.h"
#include "blendmetric/studio/panel_context.h"
#include "blendmetric/studio/rig_document.h"

namespace blendmetric::studio {

class MatrixPanel {
 public:
  // Draws the tab's contents into the current window; needs the GL context (thumbnails).
  void draw(RigDocument& doc, PanelContext& ctx);
  // The number of k-means clusters of the MDS map (2..8).
  int clusters_k() const { return clusters_k_; }
  // The pruning threshold (0: none) and what it keeps, as last drawn.
  void set_prune_threshold(double t) { prune_threshold_ = t; }
  const std::optional<PruneSummary>& prune() const { return prune_; }

 private:
  // A 96 x 96 front-view picture of row `row` of the document's expression set, drawn
  // once per set.
  unsigned thumbnail(const RigDocument& doc, int row);

  int kind_ = 2;  // 0 Euclidean, 1 parametric, 2 perceptual
  int clusters_k_ = 4;
  double prune_threshold_ = 0;  // 0: no pruning shown
  std::optional<PruneSummary> prune_;
  std::string expressions_field_;
  std::map<int, std::unique_ptr<render::RenderTarget>> thumbnails_;
  std::uint64_t thumbnails_of_ = 0;  // RigDocument::expressions_generation() they show
  std::unique_ptr<render::MeshRenderer> thumbnail_mesh_;
  std::uint64_t thumbnail_mesh_of_ = 0;  // RigDocument::id() whose rig it holds
};

}  // namespace blendmetric::studio
