#include "gui/app_window.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "base/error.h"
#include "base/file_io.h"

namespace troupe::gui {

AppWindow::AppWindow(const AppWindowOptions& o, const InputCallbacks& input) {
  glfwSetErrorCallback([](int code, const char* what) { std::fprintf(stderr, "GLFW error %d: %s\n", code, what); });
  if (!glfwInit()) throw base::Error("cannot open a window (no display? run it under xvfb-run for headless use)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw base::Error("no OpenGL 3.3 core context on this display");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(o.vsync ? 1 : 0);
  glfwSetWindowUserPointer(window_, input.user);
  if (input.key) glfwSetKeyCallback(window_, input.key);
  if (input.button) glfwSetMouseButtonCallback(window_, input.button);
  if (input.cursor) glfwSetCursorPosCallback(window_, input.cursor);
  if (input.scroll) glfwSetScrollCallback(window_, input.scroll);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsLight();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);  // chains to the callbacks installed above
  ImGui_ImplOpenGL3_Init("#version 330 core");
  glfwGetWindowSize(window_, &width, &height);
  glfwGetFramebufferSize(window_, &fb_width, &fb_height);
}

AppWindow::~AppWindow() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

bool AppWindow::should_close() const { return glfwWindowShouldClose(window_) != 0; }

void AppWindow::begin_frame() {
  glfwPollEvents();
  glfwGetWindowSize(window_, &width, &height);
  glfwGetFramebufferSize(window_, &fb_width, &fb_height);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void AppWindow::clear(float r, float g, float b) const {
  glViewport(0, 0, fb_width, fb_height);
  glClearColor(r, g, b, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void AppWindow::end_frame(bool finish) {
  ImGui::Render();
  glViewport(0, 0, fb_width, fb_height);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (finish) glFinish();
}

void AppWindow::screenshot(const std::string& path) const {
  const int w = fb_width, h = fb_height;
  std::vector<unsigned char> rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  // Blending leaves the framebuffer's alpha below 1 where things were drawn
  // translucently; the window shows it opaque, so does the picture.
  for (std::size_t k = 3; k < rgba.size(); k += 4) rgba[k] = 255;
  // OpenGL's rows run bottom-up.
  const std::size_t row = static_cast<std::size_t>(w) * 4;
  std::vector<unsigned char> line(row);
  for (int y = 0; y < h / 2; ++y) {
    unsigned char* a = rgba.data() + static_cast<std::size_t>(y) * row;
    unsigned char* b = rgba.data() + static_cast<std::size_t>(h - 1 - y) * row;
    std::memcpy(line.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, line.data(), row);
  }
  write_png(path, rgba, w, h);
}

void AppWindow::swap() const { glfwSwapBuffers(window_); }

void AppWindow::present(const std::string& shot, bool last, const std::string& final_shot) const {
  if (!shot.empty()) screenshot(shot);
  if (last && !final_shot.empty()) screenshot(final_shot);
  swap();
}

std::string AppWindow::renderer() const { return reinterpret_cast<const char*>(glGetString(GL_RENDERER)); }

void write_png(const std::string& path, const std::vector<unsigned char>& rgba, int w, int h) {
  std::string bytes;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
      },
      &bytes, w, h, 4, rgba.data(), w * 4);
  if (bytes.empty()) throw base::Error("screenshot: could not encode " + path);
  base::write_file_atomic(path, bytes);
}

}  // namespace troupe::gui
