// The viewer's window and OpenGL context: GLFW 3.3 with an OpenGL 3.3 core profile, visible or
// hidden (--offscreen), and the checks that make a missing display or an old driver an error
// with a message rather than a crash.
#pragma once

#include <stdexcept>
#include <string>

struct GLFWwindow;

namespace caligo::viewer {

// What the viewer cannot do here: no display, no OpenGL 3.3 core context, a shader that does not
// compile, a GL error after a frame. The command line reports it and exits 2.
class ViewerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WindowOptions {
  int width_px = 1600, height_px = 900;
  bool visible = true;  // false: a hidden window (its framebuffer still renders)
  std::string title = "caligo view";
};

// One at a time (GLFW is initialised by it and terminated with it). The context is current on
// the constructing thread.
class GlWindow {
 public:
  explicit GlWindow(const WindowOptions& options);
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  [[nodiscard]] GLFWwindow* handle() const { return window_; }
  [[nodiscard]] const std::string& renderer() const { return renderer_; }  // GL_RENDERER
  [[nodiscard]] const std::string& version() const { return version_; }    // GL_VERSION
  [[nodiscard]] bool visible() const { return visible_; }

 private:
  GLFWwindow* window_ = nullptr;
  std::string renderer_, version_;
  bool visible_ = true;
};

// Every error OpenGL holds (glGetError until none), as one ViewerError naming `where`.
void check_gl(const char* where);

}  // namespace caligo::viewer
