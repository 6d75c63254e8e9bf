#include "face_view.h"

namespace blendmetric::studio {

FaceView::FaceView(const Rig& rig)
    : rig_(rig), target_(4), analyzer_(rig.neutral.triangles, rig.num_vertices()), positions_(rig.neutral.vertices) {
  mesh_.set_mesh(rig.neutral);
}

void FaceView::set_positions(const Positions& positions) {
  positions_ = positions;
  mesh_.set_positions(positions_);
  values_stale_ = true;
}

void FaceView::draw(int width, int height, const render::Camera& camera, const OverlaySettings& overlay,
                    const Positions* reference) {
  render::DrawStyle style;
  style.wireframe = overlay.wireframe;
  style.landmarks = overlay.landmarks;
  style.isolines = overlay.isolines;
  const bool can_show = overlay.field != OverlayField::kDistance || reference != nullptr;
  if (overlay.field != OverlayField::kNone && can_show) {
    if (values_stale_ || values_field_ != overlay.field || values_reference_ != reference) {
      values_ = overlay_values(analyzer_, overlay.field, positions_, rig_.neutral.vertices, reference);
      mesh_.set_scalars(values_);
      values_stale_ = false;
      values_field_ = overlay.field;
      values_reference_ = reference;
    }
    signed_ = overlay_is_signed(overlay.field);
    range_ = overlay.automatic_range ? render::robust_range(values_, signed_) : overlay.range;
    style.overlay = true;
    style.range = range_;
    style.colormap = signed_ ? render::ColorMapKind::kDiverging : render::ColorMapKind::kViridis;
  }
  target_.begin(width, height, {0.16f, 0.16f, 0.18f, 1.0f});
  mesh_.draw(camera, static_cast<float>(width) / static_cast<float>(height), style);
  target_.resolve();
}

}  // namespace blendmetric::studio
