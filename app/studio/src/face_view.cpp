#include "blendmetric/studio/face_view.h"

#include <algorithm>
#include <chrono>

namespace blendmetric::studio {

FaceView::FaceView(const Rig& rig)
    : rig_(rig),
      target_(4),
      fast_target_(1),
      analyzer_(weld_triangles(rig.neutral.triangles, rig.surface_vertex), rig.num_vertices()),
      positions_(rig.neutral.vertices) {
  mesh_.set_mesh(rig.neutral);
}

void FaceView::set_positions(const Positions& positions) {
  positions_ = positions;
  mesh_.set_positions(positions_);
  ++positions_stamp_;
  drawn_stale_ = true;
}

void FaceView::adopt_pending(bool wait) {
  if (!pending_.valid()) return;
  if (!wait && pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  values_ = pending_.get();  // leaves pending_ invalid
  mesh_.set_scalars(values_);
  ++values_version_;
  values_stamp_ = pending_stamp_;
  values_field_ = pending_field_;
  values_reference_ = pending_reference_;
  drawn_stale_ = true;
}

const Eigen::VectorXd& FaceView::overlay_values(OverlayField field, const Positions* reference) {
  adopt_pending(false);
  if (values_current(field, reference)) return values_;
  const bool moved_only = values_field_ == field && values_reference_ == reference &&
                          values_.size() == rig_.num_vertices();
  // Displacement and distance are a norm per vertex: cheap enough for the frame.
  const bool surface_field =
      field != OverlayField::kDisplacement && field != OverlayField::kDistance;
  if (moved_only && surface_field && rig_.num_vertices() > kOverlayOnWorkerVertices) {
    if (!pending_.valid()) {  // one at a time; the next starts from the newest face
      pending_stamp_ = positions_stamp_;
      pending_field_ = field;
      pending_reference_ = reference;
      const Rig& rig = rig_;
      SurfaceAnalyzer& analyzer = analyzer_;
      pending_ = std::async(std::launch::async, [&rig, &analyzer, field, positions = positions_] {
        // Surface fields read no reference face.
        return blendmetric::overlay_values(analyzer, field, positions, rig.neutral.vertices,
                                           nullptr, rig.surface_vertex);
      });
    }
    return values_;  // an earlier face's, until the worker's land
  }
  compute_now(field, reference);
  return values_;
}

void FaceView::compute_now(OverlayField field, const Positions* reference) {
  adopt_pending(true);                           // the analyzer is free again
  if (values_current(field, reference)) return;  // the worker's were this face's
  values_ = blendmetric::overlay_values(analyzer_, field, positions_, rig_.neutral.vertices,
                                        reference, rig_.surface_vertex);
  mesh_.set_scalars(values_);
  ++values_version_;
  values_stamp_ = positions_stamp_;
  values_field_ = field;
  values_reference_ = reference;
}

void FaceView::wait_overlay() {
  if (values_field_ != OverlayField::kNone) compute_now(values_field_, values_reference_);
}

void FaceView::draw(int width, int height, const render::Camera& camera,
                    const OverlaySettings& overlay, const Positions* reference, bool fast) {
  adopt_pending(false);  // values from the worker redraw the view
  if (!drawn_stale_ && fast == drawn_fast_ && width == drawn_w_ && height == drawn_h_ &&
      camera == drawn_camera_ && overlay == drawn_overlay_ &&
      (overlay.field != OverlayField::kDistance || values_reference_ == reference)) {
    return;  // the texture already shows this
  }
  drawn_stale_ = false;
  drawn_fast_ = fast;
  drawn_w_ = width;
  drawn_h_ = height;
  drawn_camera_ = camera;
  drawn_overlay_ = overlay;
  render::DrawStyle style;
  style.wireframe = overlay.wireframe;
  style.landmarks = overlay.landmarks;
  style.isolines = overlay.isolines;
  const bool can_show = overlay.field != OverlayField::kDistance || reference != nullptr;
  if (overlay.field != OverlayField::kNone && can_show) {
    overlay_values(overlay.field, reference);
    signed_ = overlay_is_signed(overlay.field);
    range_ = overlay.automatic_range
                 ? render::robust_range(values_, signed_, 0.02,
                                        overlay_resolution(overlay.field, rig_.neutral.vertices))
                 : overlay.range;
    style.overlay = true;
    style.range = range_;
    style.colormap = signed_ ? render::ColorMapKind::kDiverging : render::ColorMapKind::kViridis;
  }
  render::RenderTarget& target = fast ? fast_target_ : target_;
  // Fast frames also draw at half resolution (a quarter of the pixels); the view is
  // shown stretched until the next still frame redraws it sharp.
  target.begin(fast ? std::max(1, width / 2) : width, fast ? std::max(1, height / 2) : height,
               {0.16f, 0.16f, 0.18f, 1.0f});
  mesh_.draw(camera, static_cast<float>(width) / static_cast<float>(height), style);
  target.resolve();
}

}  // namespace blendmetric::studio
