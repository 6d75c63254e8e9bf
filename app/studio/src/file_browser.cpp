#include "blendmetric/studio/file_browser.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>
#include <vector>

namespace fs = std::filesystem;

namespace blendmetric::studio {

bool FileBrowser::path_field(const char* label, std::string& path) {
  ImGui::PushID(label);
  // The field takes what the two buttons leave, so neither is cut.
  const ImGuiStyle& style = ImGui::GetStyle();
  const float buttons = ImGui::CalcTextSize("...").x + ImGui::CalcTextSize(label, nullptr, true).x +
                        4 * style.FramePadding.x + 2 * style.ItemSpacing.x;
  ImGui::SetNextItemWidth(std::max(60.0f, ImGui::GetContentRegionAvail().x - buttons));
  const bool entered = ImGui::InputText("##path", &path, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("...")) {
    target_ = &path;
    chosen_ = nullptr;
    action_ = "Open";
    path_ = path.empty() ? fs::current_path().string() : fs::absolute(path).parent_path().string();
    open_requested_ = true;
  }
  ImGui::SameLine();
  const bool clicked = ImGui::Button(label);
  ImGui::PopID();
  return entered || clicked;
}

void FileBrowser::browse_to_open() {
  target_ = nullptr;
  chosen_ = nullptr;
  action_ = "Open";
  path_ = fs::current_path().string();
  open_requested_ = true;
}

void FileBrowser::browse_to_save(const std::string& action, const std::string& suggested,
                                 std::function<void(const std::string&)> chosen) {
  target_ = nullptr;
  chosen_ = std::move(chosen);
  action_ = action;
  path_ = (fs::current_path() / suggested).string();
  open_requested_ = true;
}

void FileBrowser::draw(StudioCommands& app) {
  if (open_requested_) {
    ImGui::OpenPopup("Open file");
    open_requested_ = false;
  }
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal("Open file")) return;
  if (chosen_) {
    ImGui::TextDisabled("The file to write (type its name after the folder)");
  } else {
    ImGui::TextDisabled(
        "A rig folder, an ICT-FaceKit folder, a .gltf/.glb, an OBJ, expressions.csv or "
        "metric.json");
  }
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##browser", &path_);
  ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() - 4), true);
  std::error_code ec;
  const fs::path dir =
      fs::is_directory(path_, ec) ? fs::path(path_) : fs::path(path_).parent_path();
  if (ImGui::Selectable("..")) path_ = fs::absolute(dir).parent_path().string();
  std::vector<fs::directory_entry> entries;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    entries.push_back(*it);
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    if (a.is_directory() != b.is_directory()) return a.is_directory();
    return a.path().filename() < b.path().filename();
  });
  for (const auto& e : entries) {
    const std::string label = e.path().filename().string() + (e.is_directory() ? "/" : "");
    if (ImGui::Selectable(label.c_str(), false, ImGuiSelectableFlags_AllowDoubleClick))
      path_ = e.path().string();
  }
  ImGui::EndChild();
  if (ImGui::Button(action_.c_str(), ImVec2(120, 0))) {
    if (target_) {
      *target_ = path_;
    } else if (chosen_) {
      chosen_(path_);
    } else {
      app.open(path_);
    }
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(120, 0))) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

}  // namespace blendmetric::studio
