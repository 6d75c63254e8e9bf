#include "window_host.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <string>
#include <vector>

#include "render/gl_functions.h"
#include "render/window_context.h"

namespace blendmetric::studio {
namespace {

std::vector<std::string> g_dropped;  // filled by the drop callback on the main thread

void on_drop(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count; ++i) g_dropped.emplace_back(paths[i]);
}

}  // namespace

int run_window(const StudioOptions& options, int width, int height, bool fit_to_screen) {
  render::WindowContext window(width, height, "Blendmetric Studio", fit_to_screen);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window.window(), true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  glfwSetDropCallback(window.window(), on_drop);
  {
    StudioApp app(options);
    while (!glfwWindowShouldClose(window.window()) && !app.quit_requested()) {
      glfwPollEvents();
      for (const auto& p : g_dropped) app.open(p);
      g_dropped.clear();
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      app.frame();
      ImGui::Render();
      int w = 0, h = 0;
      glfwGetFramebufferSize(window.window(), &w, &h);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, w, h);
      glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      glfwSwapBuffers(window.window());
    }
  }  // the app saves its session here, with the context still alive
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return 0;
}

}  // namespace blendmetric::studio
