// The Morph targets panel: one slider per target of the document's rig (grouped by name
// prefix, filtered by name; a filter opens the groups it matches in) with mute, solo,
// lock, reset and a perceptual-sensitivity bar; Shift+drag moves a slider 10x finer and
// right-click edits its fit range; a group's lock holds all of it. Undo, redo, reset
// all, mirrored editing; and saving the current mix as an expression.
#pragma once

#include <cstdint>
#include <string>

#include "blendmetric/studio/panel_context.h"
#include "blendmetric/studio/rig_document.h"

namespace blendmetric::studio {

class MorphPanel {
 public:
  // Draws the panel as a fixed window at (x, y), w x h pixels. Records "slider:<target>",
  // "lock:<target>", for grouped rigs "lock-group:<group>", and "field:filter"; a new
  // document starts with an empty filter.
  void draw(RigDocument& doc, PanelContext& ctx, float x, float y, float w, float h);
  // Mirrored editing (Mirror L/R), kept with the session.
  bool& mirror() { return mirror_; }
  bool mirror() const { return mirror_; }

 private:
  std::string filter_;
  int relative_drag_ = -1;    // the slider of a drag that went fine (Shift): it stays relative
  std::string shown_filter_;  // the filter the groups were last opened for
  std::uint64_t filter_document_ = 0;  // RigDocument::id() the filter was typed on
  bool mirror_ = false;
  std::string mix_id_ = "mix1", mix_file_;
};

}  // namespace blendmetric::studio
