#include "viewport_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "imgui_helpers.h"
#include "render/image_annotation.h"
#include "widget_rects.h"

namespace blendmetric::studio {

void ViewportPanel::reset_camera(const RigDocument& doc) {
  camera_ = doc.front_camera();
  camera_framed_ = true;
  camera_document_ = doc.id();
}

void ViewportPanel::draw(RigDocument& doc, PanelContext& ctx, float x, float y, float w, float h) {
  if (camera_document_ != doc.id()) reset_camera(doc);  // a new rig starts at its front view
  // Fast while the weights move (this frame) or the camera did (the last one).
  const bool fast = doc.views_fast() || camera_moving_;
  camera_moving_ = false;  // set again below while the mouse moves the camera over a view
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Viewport", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBackground);
  int field = static_cast<int>(overlay_.field);
  ImGui::SetNextItemWidth(130);
  if (ImGui::BeginCombo("overlay", to_string(overlay_.field))) {
    for (size_t i = 0; i < overlay_names().size(); ++i) {
      if (ImGui::Selectable(overlay_names()[i].c_str(), field == static_cast<int>(i))) {
        overlay_.field = static_cast<OverlayField>(i);
        overlay_.automatic_range = true;
      }
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::Checkbox("auto range", &overlay_.automatic_range);
  if (!overlay_.automatic_range) {
    ImGui::SameLine();
    float r[2] = {static_cast<float>(overlay_.range.min), static_cast<float>(overlay_.range.max)};
    ImGui::SetNextItemWidth(150);
    if (ImGui::DragFloat2("range", r, 0.001f * std::max(1e-6f, std::abs(r[1] - r[0])) + 1e-6f)) {
      overlay_.range = {r[0], std::max(r[1], r[0] + 1e-9f)};
    }
  } else {
    overlay_.range = doc.current_view().range();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::SliderInt("isolines", &overlay_.isolines, 0, 20);
  ImGui::SameLine();
  ImGui::Checkbox("wire", &overlay_.wireframe);
  ImGui::SameLine();
  ImGui::Checkbox("landmarks", &overlay_.landmarks);
  ImGui::SameLine();
  ImGui::Checkbox("reference", &side_by_side_);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (side_by_side_) {
    const float half = (avail.x - ImGui::GetStyle().ItemSpacing.x) / 2;
    draw_face(doc, ctx, doc.current_view(), half, avail.y, "current", fast);
    ImGui::SameLine();
    draw_face(doc, ctx, doc.reference_view(), half, avail.y, ("reference: " + doc.reference_label()).c_str(), fast);
  } else {
    draw_face(doc, ctx, doc.current_view(), avail.x, avail.y, "current", fast);
  }
  ImGui::End();
}

void ViewportPanel::draw_face(RigDocument& doc, PanelContext& ctx, FaceView& view, float w, float h,
                              const char* caption, bool fast) {
  const int pw = std::max(16, static_cast<int>(w)), ph = std::max(16, static_cast<int>(h));
  const Positions* reference = &doc.live().reference_positions();
  if (camera_framed_) camera_ = doc.front_view(static_cast<float>(pw) / static_cast<float>(ph));
  view.draw(pw, ph, camera_, overlay_, reference, fast);
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::Image(as_texture(view.texture()), ImVec2(w, h), ImVec2(0, 1), ImVec2(1, 0));
  ctx.widgets.set(std::string("view:") + caption, {p.x, p.y, p.x + w, p.y + h});
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddText(ImVec2(p.x + 8, p.y + 6), IM_COL32(230, 230, 230, 255), caption);
  if (ImGui::IsItemHovered()) {
    const ImGuiIO& io = ImGui::GetIO();
    camera_moving_ = ImGui::IsMouseDragging(ImGuiMouseButton_Left) || ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                     ImGui::IsMouseDragging(ImGuiMouseButton_Middle) || io.MouseWheel != 0;
    if (camera_moving_) camera_framed_ = false;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      render::orbit(camera_, io.MouseDelta.x * 0.01f, io.MouseDelta.y * 0.01f);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
      render::pan(camera_, io.MouseDelta.x / h, io.MouseDelta.y / h);
    }
    if (io.MouseWheel != 0) render::zoom(camera_, std::pow(0.9f, io.MouseWheel));
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) reset_camera(doc);
  }
  if (overlay_.field != OverlayField::kNone) {
    // Colour bar at the right edge with the range's ends and middle.
    const float bx = p.x + w - 54, by = p.y + h * 0.25f, bh = h * 0.5f;
    const auto& r = view.range();
    for (int i = 0; i < 64; ++i) {
      const double t = 1.0 - i / 63.0;
      const Rgb c = view.signed_overlay() ? diverging(t) : viridis(t);
      dl->AddRectFilled(ImVec2(bx, by + bh * i / 64.0f), ImVec2(bx + 12, by + bh * (i + 1) / 64.0f), rgb(c));
    }
    dl->AddText(ImVec2(bx + 15, by - 6), IM_COL32(235, 235, 235, 255), render::format_value(r.max).c_str());
    dl->AddText(ImVec2(bx + 15, by + bh * 0.5f - 6), IM_COL32(235, 235, 235, 255),
                render::format_value(0.5 * (r.min + r.max)).c_str());
    dl->AddText(ImVec2(bx + 15, by + bh - 6), IM_COL32(235, 235, 235, 255), render::format_value(r.min).c_str());
    dl->AddText(ImVec2(bx - 10, by - 22), IM_COL32(235, 235, 235, 255), to_string(overlay_.field));
  }
}

}  // namespace blendmetric::studio
