#include "blendmetric/studio/status_bar.h"

#include <imgui.h>

namespace blendmetric::studio {

void StatusBar::draw(float y, float w, float height) const {
  ImGui::SetNextWindowPos(ImVec2(0, y));
  ImGui::SetNextWindowSize(ImVec2(w, height));
  ImGui::Begin(
      "##status", nullptr,
      ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  if (error_) {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", text_.c_str());
  } else {
    ImGui::TextDisabled("%s", text_.c_str());
  }
  ImGui::End();
}

}  // namespace blendmetric::studio
