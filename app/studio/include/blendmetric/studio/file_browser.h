// The Studio's file dialog (a modal popup listing a folder) and the path fields that open
// it: "File > Open..." opens what is chosen; a path field's "..." fills the field.
#pragma once

#include <functional>
#include <string>

#include "blendmetric/studio/panel_context.h"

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
  // Shows the dialog as a save dialog: the path starts at `suggested` in the working
  // directory, the button reads `action` ("Export") and calls `chosen` with the path.
  void browse_to_save(const std::string& action, const std::string& suggested,
                      std::function<void(const std::string&)> chosen);
  // Draws the dialog while it is open.
  void draw(StudioCommands& app);

 private:
  std::string path_;
  std::string* target_ = nullptr;  // the path field being filled; null: open the path
  std::function<void(const std::string&)> chosen_;  // a save dialog's action
  std::string action_ = "Open";
  bool open_requested_ = false;
};

}  // namespace blendmetric::studio
