// The Inspector's Metric tab: the document's perceptual metric (provenance, accuracy, its
// 20 heaviest feature weights), loading another one, and the quality report of the
// labels it was learned from (quality.json beside metric.json, or the shipped one's).
#pragma once

#include <string>

#include "blendmetric/studio/panel_context.h"
#include "blendmetric/studio/rig_document.h"

namespace blendmetric::studio {

class MetricPanel {
 public:
  // Draws the tab's contents into the current window.
  void draw(const RigDocument& doc, PanelContext& ctx);

 private:
  std::string metric_field_;
  std::string quality_path_, quality_text_;  // the quality.json shown, read once
};

}  // namespace blendmetric::studio
