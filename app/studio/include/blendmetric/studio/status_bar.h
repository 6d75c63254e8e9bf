// The Studio's status line: the last message (what was opened, a fit's report, an error
// in red), drawn as a strip along the bottom of the window.
#pragma once

#include <string>

namespace blendmetric::studio {

class StatusBar {
 public:
  void set(const std::string& text, bool error) {
    text_ = text;
    error_ = error;
  }
  const std::string& text() const { return text_; }
  // Draws the strip at height y, w pixels wide, `height` tall.
  void draw(float y, float w, float height) const;

 private:
  std::string text_;
  bool error_ = false;
};

}  // namespace blendmetric::studio
