#include "blendmetric/studio/viewport_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "blendmetric/render/scalar_range.h"
#include "blendmetric/studio/imgui_helpers.h"
#include "blendmetric/studio/widget_rects.h"

namespace blendmetric::studio {

namespace {

// The strip beside a view with an overlay: margins, the bar and its widest label (this
// range's, or the widest a %.3g number can be, so the strip keeps its width as values change).
float colour_bar_strip(const render::ScalarRange& range, const char* title) {
  float label_w = ImGui::CalcTextSize("-8.88e-88").x;
  for (const std::string& l : render::color_bar_labels(range))
    label_w = std::max(label_w, ImGui::CalcTextSize(l.c_str()).x);
  return std::max(8 + 12 + 4 + label_w + 8, 8 + ImGui::CalcTextSize(title).x + 8);
}
// Keys as GLFW (and ImGui's legacy key indices) number them: the digits, the keypad's.
constexpr int kKey1 = '1', kKey3 = '3', kKey5 = '5', kKeypad1 = 321, kKeypad3 = 323, kKeypad5 = 325;

bool key_pressed(int key, int keypad_key) {
  return ImGui::IsKeyPressed(key, false) || ImGui::IsKeyPressed(keypad_key, false);
}

// Toolbar layout: the next item goes on the current line when its `width` fits the
// window, else it starts the next line.
void same_line_if_fits(float width) {
  const float right = ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + width;
  if (right <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine();
}
float labelled_width(float field, const char* label) {
  return field + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
}
float checkbox_width(const char* label) { return labelled_width(ImGui::GetFrameHeight(), label); }
float button_width(const char* label) {
  return ImGui::CalcTextSize(label).x + 2 * ImGui::GetStyle().FramePadding.x;
}

}  // namespace

void ViewportPanel::reset_camera(const RigDocument& doc) {
  camera_ = doc.front_camera();
  camera_framed_ = true;
  side_ = false;
  camera_document_ = doc.id();
}

void ViewportPanel::side_camera() {
  camera_framed_ = true;
  side_ = true;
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
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse |
                   ImGuiWindowFlags_NoBackground);
  draw_toolbar(doc, ctx);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (side_by_side_) {
    const float half = (avail.x - ImGui::GetStyle().ItemSpacing.x) / 2;
    OverlaySettings current = overlay_, reference = overlay_;
    if (overlay_.field == OverlayField::kDistance) {
      reference.field = OverlayField::kNone;  // its distance to itself: zero everywhere
    } else if (overlay_.field != OverlayField::kNone && overlay_.automatic_range &&
               overlay_.shared_range) {
      current.automatic_range = reference.automatic_range =
          false;  // one scale: one colour, one value
      current.range = reference.range = shared_range(doc);
    }
    draw_face(doc, ctx, doc.current_view(), current, half, avail.y, "current", fast);
    ImGui::SameLine();
    draw_face(doc, ctx, doc.reference_view(), reference, half, avail.y,
              ("reference: " + doc.reference_label()).c_str(), fast);
  } else {
    draw_face(doc, ctx, doc.current_view(), overlay_, avail.x, avail.y, "current", fast);
  }
  ImGui::End();
}

void ViewportPanel::draw_toolbar(RigDocument& doc, PanelContext& ctx) {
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
  ctx.widgets.note_last_item("toolbar:overlay");
  same_line_if_fits(checkbox_width("auto range"));
  ImGui::Checkbox("auto range", &overlay_.automatic_range);
  ctx.widgets.note_last_item("toolbar:auto range");
  if (!overlay_.automatic_range) {
    same_line_if_fits(labelled_width(150, "range"));
    float r[2] = {static_cast<float>(overlay_.range.min), static_cast<float>(overlay_.range.max)};
    ImGui::SetNextItemWidth(150);
    if (ImGui::DragFloat2("range", r, 0.001f * std::max(1e-6f, std::abs(r[1] - r[0])) + 1e-6f)) {
      overlay_.range = {r[0], std::max(r[1], r[0] + 1e-9f)};
    }
    ctx.widgets.note_last_item("toolbar:range");
  } else {
    overlay_.range = doc.current_view().range();
  }
  same_line_if_fits(labelled_width(80, "isolines"));
  ImGui::SetNextItemWidth(80);
  ImGui::SliderInt("isolines", &overlay_.isolines, 0, 20);
  ctx.widgets.note_last_item("toolbar:isolines");
  for (auto [label, value] :
       {std::pair{"wire", &overlay_.wireframe}, std::pair{"landmarks", &overlay_.landmarks},
        std::pair{"reference", &side_by_side_}}) {
    same_line_if_fits(checkbox_width(label));
    ImGui::Checkbox(label, value);
    ctx.widgets.note_last_item(std::string("toolbar:") + label);
  }
  // Camera presets, with Blender's keys.
  same_line_if_fits(button_width("Front"));
  if (ImGui::Button("Front")) reset_camera(doc);
  ctx.widgets.note_last_item("toolbar:Front");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("front view (key 1)");
  same_line_if_fits(button_width("Side"));
  if (ImGui::Button("Side")) side_camera();
  ctx.widgets.note_last_item("toolbar:Side");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("side view (key 3)");
  same_line_if_fits(checkbox_width("ortho"));
  ImGui::Checkbox("ortho", &orthographic_);
  ctx.widgets.note_last_item("toolbar:ortho");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("orthographic projection (key 5)");
  if (!ImGui::GetIO().WantTextInput) {
    if (key_pressed(kKey1, kKeypad1)) reset_camera(doc);
    if (key_pressed(kKey3, kKeypad3)) side_camera();
    if (key_pressed(kKey5, kKeypad5)) orthographic_ = !orthographic_;
  }
}

const render::ScalarRange& ViewportPanel::shared_range(RigDocument& doc) {
  const Positions* reference = &doc.live().reference_positions();
  const Eigen::VectorXd& a = doc.current_view().overlay_values(overlay_.field, reference);
  const Eigen::VectorXd& b = doc.reference_view().overlay_values(overlay_.field, reference);
  const SharedRangeKey key{doc.id(), overlay_.field, doc.current_view().values_version(),
                           doc.reference_view().values_version()};
  if (!(key == shared_range_key_)) {  // the robust range sorts every value: only when they change
    shared_range_ =
        render::shared_robust_range({&a, &b}, overlay_is_signed(overlay_.field), 0.02,
                                    overlay_resolution(overlay_.field, doc.rig().neutral.vertices));
    shared_range_key_ = key;
  }
  return shared_range_;
}

void ViewportPanel::draw_face(RigDocument& doc, PanelContext& ctx, FaceView& view,
                              const OverlaySettings& overlay, float w, float h, const char* caption,
                              bool fast) {
  const float full_w = w;
  if (overlay.field != OverlayField::kNone)
    w = std::max(16.0f, w - colour_bar_strip(view.range(), to_string(overlay.field)));
  const int pw = std::max(16, static_cast<int>(w)), ph = std::max(16, static_cast<int>(h));
  const Positions* reference = &doc.live().reference_positions();
  const float aspect = static_cast<float>(pw) / static_cast<float>(ph);
  if (camera_framed_) camera_ = side_ ? doc.side_view(aspect) : doc.front_view(aspect);
  camera_.orthographic = orthographic_;
  view.draw(pw, ph, camera_, overlay, reference, fast);
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::Image(as_texture(view.texture()), ImVec2(w, h), ImVec2(0, 1), ImVec2(1, 0));
  ctx.widgets.set(std::string("view:") + caption, {p.x, p.y, p.x + w, p.y + h});
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddText(ImVec2(p.x + 8, p.y + 6), IM_COL32(230, 230, 230, 255), caption);
  if (ImGui::IsItemHovered()) {
    const ImGuiIO& io = ImGui::GetIO();
    camera_moving_ = ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
                     ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                     ImGui::IsMouseDragging(ImGuiMouseButton_Middle) || io.MouseWheel != 0;
    if (camera_moving_) camera_framed_ = false;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      render::orbit(camera_, io.MouseDelta.x * 0.01f, io.MouseDelta.y * 0.01f);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
        ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
      render::pan(camera_, io.MouseDelta.x / h, io.MouseDelta.y / h);
    }
    if (io.MouseWheel != 0) render::zoom(camera_, std::pow(0.9f, io.MouseWheel));
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) reset_camera(doc);
  }
  if (overlay.field != OverlayField::kNone) {
    // The colour bar in the strip right of the face, never on it.
    const WidgetRect bar = draw_color_bar(dl, {p.x + w, p.y, p.x + full_w, p.y + h}, view.range(),
                                          view.signed_overlay(), to_string(overlay.field));
    ctx.widgets.set(std::string("colorbar:") + caption, bar);
  } else if (overlay_.field == OverlayField::kDistance) {
    dl->AddText(ImVec2(p.x + 8, p.y + 6 + ImGui::GetTextLineHeightWithSpacing()),
                IM_COL32(190, 190, 190, 255), "(distances are measured to this face)");
  }
  ImGui::SameLine(0, 0);
  ImGui::Dummy(ImVec2(full_w - w, h));  // the strip, so the next view starts after it
}

WidgetRect draw_color_bar(ImDrawList* dl, const WidgetRect& view, const render::ScalarRange& range,
                          bool signed_map, const char* title) {
  // Laid out from the measured text, so no label runs past the view's right edge.
  const std::vector<std::string> labels = render::color_bar_labels(range);
  float label_w = 0;
  for (const std::string& l : labels) label_w = std::max(label_w, ImGui::CalcTextSize(l.c_str()).x);
  const float margin = 8, gap = 4, bar_w = 12, line_h = ImGui::GetTextLineHeight();
  const float h = view.y1 - view.y0;
  const float bx = std::max(view.x0 + margin, view.x1 - margin - label_w - gap - bar_w);
  const float by = view.y0 + h * 0.25f, bh = range.flat ? line_h : h * 0.5f;
  const ImU32 text = IM_COL32(235, 235, 235, 255);
  if (range.flat) {
    // One colour (the map's low end, or a diverging map's zero) and what it means.
    dl->AddRectFilled(ImVec2(bx, by), ImVec2(bx + bar_w, by + bh),
                      rgb(signed_map ? diverging(0.5) : viridis(0.0)));
    dl->AddRect(ImVec2(bx, by), ImVec2(bx + bar_w, by + bh),
                IM_COL32(200, 200, 200, 255));  // seen on the face too
    dl->AddText(ImVec2(bx + bar_w + gap, by), text, labels[0].c_str());
  } else {
    for (int i = 0; i < 64; ++i) {
      const double t = 1.0 - i / 63.0;
      const Rgb c = signed_map ? diverging(t) : viridis(t);
      dl->AddRectFilled(ImVec2(bx, by + bh * i / 64.0f),
                        ImVec2(bx + bar_w, by + bh * (i + 1) / 64.0f), rgb(c));
    }
    for (size_t i = 0; i < labels.size(); ++i) {  // max, middle, min
      const float y = by + bh * 0.5f * static_cast<float>(i) - 0.5f * line_h;
      dl->AddText(ImVec2(bx + bar_w + gap, y), text, labels[i].c_str());
    }
  }
  const float title_w = ImGui::CalcTextSize(title).x;
  const float tx = std::max(view.x0 + margin, std::min(bx, view.x1 - margin - title_w));
  dl->AddText(ImVec2(tx, by - line_h - 8), text, title);
  return {std::min(bx, tx), by - line_h - 8, std::max(bx + bar_w + gap + label_w, tx + title_w),
          by + bh + 0.5f * line_h};
}

}  // namespace blendmetric::studio
