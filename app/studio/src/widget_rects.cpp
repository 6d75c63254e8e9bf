#include "blendmetric/studio/widget_rects.h"

#include <imgui.h>

namespace blendmetric::studio {

void WidgetRects::note_last_item(const std::string& name) {
  rects_[name] = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectMax().x,
                  ImGui::GetItemRectMax().y};
}

std::optional<WidgetRect> WidgetRects::find(const std::string& name) const {
  const auto it = rects_.find(name);
  if (it == rects_.end()) return std::nullopt;
  return it->second;
}

}  // namespace blendmetric::studio
