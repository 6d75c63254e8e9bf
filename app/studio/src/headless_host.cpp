#include "blendmetric/studio/headless_host.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include "blendmetric/render/gl_functions.h"

namespace blendmetric::studio {

HeadlessHost::HeadlessHost(int width, int height, const StudioOptions& options)
    : context_(render::create_offscreen_context()), width_(width), height_(height) {
  IMGUI_CHECKVERSION();
  imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui_);  // another host may be alive: each has its own UI context
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layout comes from the app, nothing written beside the user's files
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  // Key indices as the GLFW backend maps them, so the app reads keys the same way.
  io.KeyMap[ImGuiKey_LeftArrow] = GLFW_KEY_LEFT;
  io.KeyMap[ImGuiKey_RightArrow] = GLFW_KEY_RIGHT;
  io.KeyMap[ImGuiKey_A] = GLFW_KEY_A;
  io.KeyMap[ImGuiKey_C] = GLFW_KEY_C;
  io.KeyMap[ImGuiKey_Y] = GLFW_KEY_Y;
  io.KeyMap[ImGuiKey_Z] = GLFW_KEY_Z;
  io.KeyMap[ImGuiKey_Enter] = GLFW_KEY_ENTER;
  io.KeyMap[ImGuiKey_Escape] = GLFW_KEY_ESCAPE;
  ImGui::StyleColorsDark();
  ImGui_ImplOpenGL3_Init("#version 330 core");
  target_ = std::make_unique<render::RenderTarget>(1);
  app_ = std::make_unique<StudioApp>(options);
}

HeadlessHost::~HeadlessHost() {
  context_->make_current();
  ImGui::SetCurrentContext(imgui_);
  app_.reset();
  target_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(imgui_);
}

void HeadlessHost::frame() {
  context_->make_current();
  ImGui::SetCurrentContext(imgui_);
  ImGuiIO& io = ImGui::GetIO();
  io.DeltaTime = 1.0f / 60.0f;
  if (release_key_ >= 0) {
    io.KeysDown[release_key_] = false;
    release_key_ = -1;
  }
  if (pending_key_ >= 0) {
    io.KeysDown[pending_key_] = true;
    release_key_ = pending_key_;
    pending_key_ = -1;
  }
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  app_->frame();
  ImGui::Render();
  target_->begin(width_, height_, {0.1f, 0.1f, 0.11f, 1.0f});
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  target_->resolve();
}

void HeadlessHost::mouse_move(float x, float y) {
  ImGui::SetCurrentContext(imgui_);
  ImGui::GetIO().MousePos = ImVec2(x, y);
}

void HeadlessHost::mouse_button(bool down, int button) {
  ImGui::SetCurrentContext(imgui_);
  ImGui::GetIO().MouseDown[button] = down;
}
void HeadlessHost::key_press(int glfw_key) { pending_key_ = glfw_key; }

void HeadlessHost::hold_shift(bool down) {
  ImGui::SetCurrentContext(imgui_);
  ImGui::GetIO().KeyShift = down;
}

void HeadlessHost::type_text(const std::string& text) {
  ImGui::SetCurrentContext(imgui_);
  ImGui::GetIO().AddInputCharactersUTF8(text.c_str());
}

void HeadlessHost::drag(float x0, float y0, float x1, float y1, int steps) {
  mouse_move(x0, y0);
  frame();
  mouse_button(true);
  frame();
  for (int i = 1; i <= steps; ++i) {
    mouse_move(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps);
    frame();
  }
  mouse_button(false);
  frame();
}

void HeadlessHost::click(float x, float y) { drag(x, y, x, y, 1); }

render::Image HeadlessHost::screenshot() const {
  context_->make_current();
  return target_->read_pixels();
}

}  // namespace blendmetric::studio
