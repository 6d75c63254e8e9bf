// The assistant's section of the Distances panel (Eq. 8): fits the weights to the
// reference perceptually, and geometrically for comparison, on the document's background
// job, and shows the two side by side.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/assistant/geometric_fit.h"
#include "blendmetric/assistant/perceptual_fit.h"
#include "blendmetric/studio/face_view.h"
#include "blendmetric/studio/panel_context.h"
#include "blendmetric/studio/rig_document.h"

namespace blendmetric::studio {

struct FitResult {
  PerceptualFitSummary perceptual;
  GeometricFitSummary geometric;
  bool has_geometric = false;
  double geometric_perceptual_distance = 0;  // D at the geometric fit's weights
  std::string report;                        // ReferenceFitSummary::brief_report()
  std::vector<std::string> locked;           // targets the fit held at their value
  std::vector<std::string> hidden;           // muted or outside the solo: held at 0
  int limited = 0;                           // other targets held within a narrower range
};

class FitPanel {
 public:
  // Draws the fit button (disabled while the job runs), the L1 alpha and, once a fit of
  // this document finished, its table, the geometric/perceptual toggle and a button that
  // sets `overlay` to the distance field.
  void draw(RigDocument& doc, PanelContext& ctx, OverlaySettings& overlay);
  // Starts the fit from the current sliders to the reference (the geometric answer, then
  // Eq. 8 from it: the sequence `blendmetric fit` runs), within the document's limits
  // (locked targets keep their current value; the status line says why when the limits
  // cannot be met, and nothing starts). When it finishes the perceptual
  // weights replace the sliders as one undoable step and its brief report goes to the
  // status line; cancelled, the status line says "fit cancelled" and nothing changes.
  void start(RigDocument& doc, StudioCommands& app);
  // Shows the geometric fit's weights instead of the perceptual one's (or back).
  void show_geometric(RigDocument& doc, bool geometric);
  // The last fit of `doc`; none before one finished, or when it was of another document
  // or of another reference or metric (RigDocument::generation()).
  const std::optional<FitResult>& result(const RigDocument& doc) const;

 private:
  std::optional<FitResult> result_;
  std::uint64_t result_generation_ = 0;  // RigDocument::generation() the result was fitted at
  double alpha_ = 0;
  bool showing_geometric_ = false;
};

}  // namespace blendmetric::studio
