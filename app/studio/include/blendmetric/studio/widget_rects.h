// Where the Studio's named widgets were drawn in the last frame, so tests (and synthetic
// input) can click a slider, a button, a tab or a view by name.
#pragma once

#include <map>
#include <optional>
#include <string>

namespace blendmetric::studio {

// Screen rectangle of a widget in the last frame (pixels, origin top left).
struct WidgetRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float cx() const { return 0.5f * (x0 + x1); }
  float cy() const { return 0.5f * (y0 + y1); }
};

// The rectangles by name ("slider:happy", "button:pin", "tab:Expressions", "view:current",
// "matrix", ...); cleared at the start of each frame, filled while the panels draw.
class WidgetRects {
 public:
  void clear() { rects_.clear(); }
  // Records the last ImGui item's rectangle under `name`.
  void note_last_item(const std::string& name);
  void set(const std::string& name, const WidgetRect& rect) { rects_[name] = rect; }
  // The rectangle drawn under `name` this frame, or nullopt when none was.
  std::optional<WidgetRect> find(const std::string& name) const;

 private:
  std::map<std::string, WidgetRect> rects_;
};

}  // namespace blendmetric::studio
