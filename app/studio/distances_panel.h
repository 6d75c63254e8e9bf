// The Inspector's Distances tab: the reference (pin the current mix, neutral, a row of the
// expression set, a face file), the three distances from the current face to it, the fit
// section (FitPanel) and each slider's perceptual sensitivity dD/dw, largest first.
#pragma once

#include <string>

#include "face_view.h"
#include "fit_panel.h"
#include "panel_context.h"
#include "rig_document.h"

namespace blendmetric::studio {

class DistancesPanel {
 public:
  // Draws the tab's contents into the current window; the fit section may set `overlay`.
  void draw(RigDocument& doc, PanelContext& ctx, OverlaySettings& overlay);
  FitPanel& fit() { return fit_; }
  const FitPanel& fit() const { return fit_; }

 private:
  FitPanel fit_;
  std::string reference_file_field_;
};

}  // namespace blendmetric::studio
