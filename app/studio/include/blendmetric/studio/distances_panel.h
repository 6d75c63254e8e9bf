// The Inspector's Distances tab: the reference (pin the current mix, neutral, a row of the
// expression set, a face file), the three distances from the current face to it (each
// with its ratio to the rig's typical single-target distance), the fit
// section (FitPanel) and each slider's perceptual sensitivity dD/dw, largest first.
#pragma once

#include <string>
#include <vector>

#include "blendmetric/studio/face_view.h"
#include "blendmetric/studio/fit_panel.h"
#include "blendmetric/studio/panel_context.h"
#include "blendmetric/studio/rig_document.h"

namespace blendmetric::studio {

class DistancesPanel {
 public:
  // Draws the tab's contents into the current window; the fit section may set `overlay`.
  void draw(RigDocument& doc, PanelContext& ctx, OverlaySettings& overlay);
  // The readout lines as last drawn, "Perceptual 0.42 (0.8x a typical target)", then
  // Euclidean and Parametric.
  const std::vector<std::string>& shown_readout() const { return shown_readout_; }
  FitPanel& fit() { return fit_; }
  const FitPanel& fit() const { return fit_; }

 private:
  FitPanel fit_;
  std::string reference_file_field_;
  std::vector<std::string> shown_readout_;
};

}  // namespace blendmetric::studio
