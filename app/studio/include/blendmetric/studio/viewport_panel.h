// The Viewport: the current face and, side by side, the reference, drawn with one orbit
// camera (drag to orbit, right/middle drag to pan, wheel to zoom, double-click to reset)
// and the overlay the toolbar picks (field, range, isolines, wireframe, landmarks), with
// a colour bar beside each view (never on the face). Until the camera moves each view is
// framed for its own aspect. Camera presets as in Blender: 1 front, 3 side, 5 toggles
// orthographic (toolbar buttons and the View menu too). The toolbar wraps to the panel.
// Under the automatic range both views of one field share one range
// (OverlaySettings::shared_range); in distance mode the reference view shows its face only.
#pragma once

#include <cstdint>

#include "blendmetric/render/camera.h"
#include "blendmetric/studio/face_view.h"
#include "blendmetric/studio/panel_context.h"
#include "blendmetric/studio/rig_document.h"
#include "blendmetric/studio/widget_rects.h"

struct ImDrawList;

namespace blendmetric::studio {

// Draws a colour bar for `range` inside `view` (screen pixels) at its right edge, the
// labels of render::color_bar_labels beside it (one swatch and "no difference" /
// "constant c" for a flat range) and `title` above, all measured to fit inside the view.
// Returns the rectangle they cover.
WidgetRect draw_color_bar(ImDrawList* dl, const WidgetRect& view, const render::ScalarRange& range,
                          bool signed_map, const char* title);

class ViewportPanel {
 public:
  // Draws the panel as a fixed window at (x, y), w x h pixels. Records "view:<caption>"
  // (the face's image), "colorbar:<caption>" and "toolbar:<item>".
  // The views draw fast while the document's weights or the camera move.
  void draw(RigDocument& doc, PanelContext& ctx, float x, float y, float w, float h);
  // Back to the document's front view, framed per view.
  void reset_camera(const RigDocument& doc);
  // The framed side view (from +x) instead of the front; reset_camera() goes back.
  void side_camera();
  // Orthographic (parallel) projection on or off, keeping the camera where it is.
  bool& orthographic() { return orthographic_; }
  // The camera the views were last drawn with.
  const render::Camera& camera() const { return camera_; }

  OverlaySettings& overlay() { return overlay_; }
  const OverlaySettings& overlay() const { return overlay_; }
  bool& side_by_side() { return side_by_side_; }
  bool side_by_side() const { return side_by_side_; }

 private:
  void draw_toolbar(RigDocument& doc, PanelContext& ctx);
  void draw_face(RigDocument& doc, PanelContext& ctx, FaceView& view,
                 const OverlaySettings& overlay, float w, float h, const char* caption, bool fast);
  // The automatic range both views share: shared_robust_range of their values of the
  // field, cached until either's values change.
  const render::ScalarRange& shared_range(RigDocument& doc);

  struct SharedRangeKey {
    std::uint64_t document = 0;
    OverlayField field = OverlayField::kNone;
    std::uint64_t current = 0, reference = 0;  // FaceView::values_version()
    bool operator==(const SharedRangeKey&) const = default;
  };

  OverlaySettings overlay_;
  bool side_by_side_ = true;
  render::Camera camera_;
  bool camera_framed_ = true;  // a preset view: each view framed for its own aspect
  bool side_ = false;          // the framed preset is the side view
  bool orthographic_ = false;
  bool camera_moving_ = false;
  std::uint64_t camera_document_ = 0;  // RigDocument::id() the camera was reset for
  render::ScalarRange shared_range_;
  SharedRangeKey shared_range_key_;
};

}  // namespace blendmetric::studio
