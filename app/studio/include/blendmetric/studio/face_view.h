// One 3D view of a face in the Studio: its own mesh buffers, overlay values and render
// target, drawn with a camera the views share (side by side, they orbit together).
#pragma once

#include <cstdint>
#include <future>
#include <memory>

#include "blendmetric/features/vertex_overlay.h"
#include "blendmetric/geometry/vertex_welding.h"
#include "blendmetric/render/camera.h"
#include "blendmetric/render/mesh_renderer.h"
#include "blendmetric/render/render_target.h"

namespace blendmetric::studio {

struct OverlaySettings {
  OverlayField field = OverlayField::kNone;
  bool automatic_range = true;  // robust_range() of the values, else `range`
  bool shared_range = true;     // side by side, one automatic range for both views of a field
  render::ScalarRange range;
  int isolines = 0;
  bool wireframe = false, landmarks = false;

  // Equal when they draw the same: `range` counts only when it is not automatic.
  bool operator==(const OverlaySettings& o) const {
    const bool same_range =
        automatic_range || (range.min == o.range.min && range.max == o.range.max);
    return field == o.field && automatic_range == o.automatic_range && same_range &&
           shared_range == o.shared_range && isolines == o.isolines && wireframe == o.wireframe &&
           landmarks == o.landmarks;
  }
};

// Above this many vertices a moved face's overlay is computed on a worker thread
// (ICT-FaceKit's saliency takes a third of a second; the sample face's a few ms).
inline constexpr int kOverlayOnWorkerVertices = 10000;

class FaceView {
 public:
  explicit FaceView(const Rig& rig);
  // New face positions; the overlay is recomputed on the next draw() when it shows one.
  void set_positions(const Positions& positions);
  void set_landmarks(const std::vector<int>& landmarks) { mesh_.set_landmarks(landmarks); }
  // Renders into the view's texture at width x height. `reference` feeds the distance
  // overlay (may be null otherwise).
  // `fast` (while a slider or the camera moves) draws at half resolution without
  // multisampling, ~16x less fragment work on a software rasteriser; the next still frame
  // redraws it sharp and smooth.
  // An unchanged view is not drawn again.
  void draw(int width, int height, const render::Camera& camera, const OverlaySettings& overlay,
            const Positions* reference, bool fast = false);
  void invalidate_overlay() {
    ++positions_stamp_;
    drawn_stale_ = true;
  }
  // The values of `field` on this face (`reference` as for draw()); values_version()
  // changes whenever they are replaced. On a rig of more than kOverlayOnWorkerVertices
  // vertices, a face that moved (same field and reference) gets its curvature or saliency
  // from a worker thread: this returns the newest finished values (of an earlier face) at once and
  // the view is redrawn when the new ones land, so a frame never waits on saliency or curvature. A
  // new field or reference, and smaller rigs, are computed here and now.
  const Eigen::VectorXd& overlay_values(OverlayField field, const Positions* reference);
  std::uint64_t values_version() const { return values_version_; }
  // Whether the worker is computing values (the window keeps drawing until they land).
  bool overlay_busy() const { return pending_.valid(); }
  // Blocks until the values of the current face are there (tests, screenshots).
  void wait_overlay();
  unsigned texture() const { return drawn_fast_ ? fast_target_.texture() : target_.texture(); }
  // Whether the texture holds a fast frame, to be redrawn sharp by a still one.
  bool drawn_fast() const { return drawn_fast_; }
  // The range the last draw mapped its overlay onto, and whether it was signed.
  const render::ScalarRange& range() const { return range_; }
  bool signed_overlay() const { return signed_; }
  const Positions& positions() const { return positions_; }
  render::Image read_pixels() const {
    return drawn_fast_ ? fast_target_.read_pixels() : target_.read_pixels();
  }

 private:
  const Rig& rig_;
  render::MeshRenderer mesh_;
  render::RenderTarget target_, fast_target_;
  // Takes a finished worker result, if any, as the view's values (UI thread).
  void adopt_pending(bool wait);
  // The values of `field` for the current face, computed here when the worker's are not.
  void compute_now(OverlayField field, const Positions* reference);
  bool values_current(OverlayField field, const Positions* reference) const {
    return values_stamp_ == positions_stamp_ && values_field_ == field &&
           values_reference_ == reference;
  }

  SurfaceAnalyzer analyzer_;  // used by one computation at a time: here or on the worker
  Positions positions_;
  Eigen::VectorXd values_;
  std::uint64_t values_version_ = 0;
  // positions_stamp_ counts face changes; values_stamp_ is the face values_ belong to.
  std::uint64_t positions_stamp_ = 1, values_stamp_ = 0;
  OverlayField values_field_ = OverlayField::kNone;
  const Positions* values_reference_ = nullptr;
  // The worker's computation: of face pending_stamp_ (declared after the analyzer it uses,
  // so it is waited for first on destruction).
  std::future<Eigen::VectorXd> pending_;
  std::uint64_t pending_stamp_ = 0;
  OverlayField pending_field_ = OverlayField::kNone;
  const Positions* pending_reference_ = nullptr;
  render::ScalarRange range_;
  bool signed_ = false;
  // What the texture shows, so an unchanged view is not drawn again.
  bool drawn_stale_ = true, drawn_fast_ = false;
  int drawn_w_ = 0, drawn_h_ = 0;
  render::Camera drawn_camera_;
  OverlaySettings drawn_overlay_;
};

}  // namespace blendmetric::studio
