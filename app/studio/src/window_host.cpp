#include "blendmetric/studio/window_host.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <cstdint>
#include <string>
#include <vector>

#include "blendmetric/render/gl_functions.h"
#include "blendmetric/render/window_context.h"

namespace blendmetric::studio {
namespace {

// Frames drawn after the last input event: Dear ImGui needs 2-3 to settle (hover states,
// a click's release, windows measuring their contents).
constexpr int kSettleFrames = 3;
// While idle the window still draws one frame this often (the autosave's clock).
constexpr double kIdleWaitSeconds = 1.0;

// Filled by the callbacks on the main thread (GLFW calls them from glfwPollEvents and
// glfwWaitEvents*); Dear ImGui's own callbacks are chained after these.
std::vector<std::string> g_dropped;
std::uint64_t g_events = 0;  // input and window events seen

void on_drop(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count; ++i) g_dropped.emplace_back(paths[i]);
  ++g_events;
}
void on_cursor(GLFWwindow*, double, double) { ++g_events; }
void on_button(GLFWwindow*, int, int, int) { ++g_events; }
void on_scroll(GLFWwindow*, double, double) { ++g_events; }
void on_key(GLFWwindow*, int, int, int, int) { ++g_events; }
void on_char(GLFWwindow*, unsigned) { ++g_events; }
void on_enter(GLFWwindow*, int) { ++g_events; }
void on_focus(GLFWwindow*, int) { ++g_events; }
void on_size(GLFWwindow*, int, int) { ++g_events; }
void on_refresh(GLFWwindow*) { ++g_events; }

// Before ImGui_ImplGlfw_InitForOpenGL(window, true), which keeps these and calls them
// from its own.
void install_event_counters(GLFWwindow* window) {
  glfwSetDropCallback(window, on_drop);
  glfwSetCursorPosCallback(window, on_cursor);
  glfwSetMouseButtonCallback(window, on_button);
  glfwSetScrollCallback(window, on_scroll);
  glfwSetKeyCallback(window, on_key);
  glfwSetCharCallback(window, on_char);
  glfwSetCursorEnterCallback(window, on_enter);
  glfwSetWindowFocusCallback(window, on_focus);
  glfwSetFramebufferSizeCallback(window, on_size);
  glfwSetWindowRefreshCallback(window, on_refresh);
}

}  // namespace

int run_window(const StudioOptions& options, int width, int height, bool fit_to_screen) {
  render::WindowContext window(width, height, "Blendmetric Studio", fit_to_screen);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  install_event_counters(window.window());
  ImGui_ImplGlfw_InitForOpenGL(window.window(), true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  {
    StudioApp app(options);
    // Draws on events: frames run while input comes, kSettleFrames after it, and while
    // the app has something moving or computing (wants_frames); otherwise the loop
    // sleeps in glfwWaitEventsTimeout.
    int settle = kSettleFrames;
    std::uint64_t seen = g_events;
    while (!glfwWindowShouldClose(window.window()) && !app.quit_requested()) {
      if (settle > 0 || app.wants_frames()) {
        glfwPollEvents();
      } else {
        glfwWaitEventsTimeout(kIdleWaitSeconds);
      }
      if (g_events != seen) {
        seen = g_events;
        settle = kSettleFrames;
      } else if (settle > 0) {
        --settle;
      }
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
