// The Studio's file dialog (a modal popup listing a folder) and the path fields that open
// it: "File > Open..." opens what is chosen; a path field's "..." fills the field.
#pragma once

#include <string>

#include "panel_context.h"

namespace blendmetric::studio {

class FileBrowser {
 public:
  // A path text field, a "..." button that browses into the field and a `label` button.
  // Returns true when Enter was pressed in the field or the button clicked. `path` must
  // outlive the dialog (a panel's member).
  bool path_field(const char* label, std::string& path);
  // Shows the dialog from the next draw(), in the working directory; "Open" then opens
  // the chosen path through StudioCommands::open.
  void browse_to_open();
  // Draws the dialog while it is open.
  void draw(StudioCommands& app);

 private:
  std::string path_;
  std::string* target_ = nullptr;  // the path field being filled; null: open the path
  bool open_requested_ = false;
};

}  // namespace blendmetric::studio
