// A GLFW window with an OpenGL 3.3 core context and Dear ImGui, as both
// studio tools use it (`troupe edit`, `troupe view`): creation with clear
// errors, one frame's begin/end, screenshots (PNG, written atomically).
#pragma once

#include <string>
#include <vector>

struct GLFWwindow;

namespace troupe::gui {

struct AppWindowOptions {
  std::string title;
  int width = 1280, height = 800;  // window pixels
  bool vsync = true;               // off for headless runs and benchmarks
};

// A tool's GLFW input callbacks (any may be null); `user` is what
// glfwGetWindowUserPointer returns in them.
struct InputCallbacks {
  void* user = nullptr;
  void (*key)(GLFWwindow*, int key, int scancode, int action, int mods) = nullptr;
  void (*button)(GLFWwindow*, int button, int action, int mods) = nullptr;
  void (*cursor)(GLFWwindow*, double x, double y) = nullptr;
  void (*scroll)(GLFWwindow*, double dx, double dy) = nullptr;
};

class AppWindow {
 public:
  // Opens the window and installs the input callbacks before Dear ImGui
  // chains its own to them. Throws base::Error when there is no display
  // or no OpenGL 3.3 core.
  AppWindow(const AppWindowOptions& options, const InputCallbacks& input);
  ~AppWindow();
  AppWindow(const AppWindow&) = delete;
  AppWindow& operator=(const AppWindow&) = delete;

  GLFWwindow* handle() const { return window_; }
  bool should_close() const;
  // Polls events, reads the sizes, starts a Dear ImGui frame.
  void begin_frame();
  // Clears the framebuffer (call after begin_frame, before drawing).
  void clear(float r, float g, float b) const;
  // Draws the Dear ImGui frame over what was drawn; `finish` waits for the
  // GPU (for frame timing).
  void end_frame(bool finish);
  // The framebuffer as a PNG (call after end_frame, before swap).
  void screenshot(const std::string& path) const;
  void swap() const;
  // Ends a frame: the screenshots asked for (this frame's `shot` and, on
  // the `last` frame, `final_shot`; "" : none), then the swap.
  void present(const std::string& shot, bool last, const std::string& final_shot) const;

  int width = 0, height = 0;        // window pixels
  int fb_width = 0, fb_height = 0;  // framebuffer pixels
  double pixel_ratio() const { return width > 0 ? static_cast<double>(fb_width) / width : 1.0; }
  std::string renderer() const;  // GL_RENDERER

 private:
  GLFWwindow* window_ = nullptr;
};

// Writes RGBA pixels (top row first) as a PNG, atomically.
void write_png(const std::string& path, const std::vector<unsigned char>& rgba, int width, int height);

}  // namespace troupe::gui
