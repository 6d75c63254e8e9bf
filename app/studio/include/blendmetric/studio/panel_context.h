// What a Studio panel may use besides the document it draws: the application's commands
// (opening files, which may replace the document; the status line), the file browser
// behind its path fields and the widget rectangles tests click by name.
#pragma once

#include <string>

namespace blendmetric::studio {

class FileBrowser;
class WidgetRects;

// The application-level operations a panel asks for; StudioApp implements them (they
// touch the session, the status line, or replace the document).
class StudioCommands {
 public:
  // Opens a rig, a reference face, an expressions CSV or a metric.json, by what the path is.
  virtual void open(const std::string& path) = 0;
  // Reads an expression set for the matrix panel and computes its matrices.
  virtual void load_expressions(const std::string& path) = 0;
  // Replaces the perceptual metric (empty: the shipped default).
  virtual void load_metric(const std::string& path) = 0;
  // Appends the current mix to an expressions CSV as `id`.
  virtual void save_mix_as_expression(const std::string& id, const std::string& file) = 0;
  // Shows `text` in the status line, in red when `error`.
  virtual void set_status(const std::string& text, bool error) = 0;

 protected:
  ~StudioCommands() = default;
};

struct PanelContext {
  StudioCommands& app;
  FileBrowser& browser;
  WidgetRects& widgets;
};

}  // namespace blendmetric::studio
