#include "caligo/viewer/gl_window.hpp"

#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gl.hpp"

namespace caligo::viewer {
namespace {

std::string last_glfw_error;

void remember_error(int code, const char* description) {
  last_glfw_error = std::string(description ? description : "unknown") + " (GLFW error 0x" +
                    [code] {
                      char buf[16];
                      std::snprintf(buf, sizeof buf, "%X", static_cast<unsigned>(code));
                      return std::string(buf);
                    }() +
                    ")";
}

std::string gl_string(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "";
}

}  // namespace

GlWindow::GlWindow(const WindowOptions& options) : visible_(options.visible) {
  if (options.width_px < 16 || options.height_px < 16 || options.width_px > 16384 ||
      options.height_px > 16384) {
    throw ViewerError("view: the window must be 16..16384 pixels a side");
  }
  glfwSetErrorCallback(remember_error);
  last_glfw_error.clear();
  if (glfwInit() != GLFW_TRUE) {
    throw ViewerError(
        "view: no display to open a window on (GLFW: " + last_glfw_error +
        "); set DISPLAY, or run under xvfb-run (Debian's xvfb) for a headless session");
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
  window_ = glfwCreateWindow(options.width_px, options.height_px, options.title.c_str(), nullptr,
                             nullptr);
  if (window_ == nullptr) {
    const std::string why = last_glfw_error;
    glfwTerminate();
    throw ViewerError("view: no OpenGL 3.3 core context on this display (GLFW: " + why +
                      "); the GPU raster path needs OpenGL 3.3 (GLSL 330)");
  }
  glfwMakeContextCurrent(window_);
  renderer_ = gl_string(GL_RENDERER), version_ = gl_string(GL_VERSION);
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw ViewerError("view: the OpenGL context is " + std::to_string(major) + "." +
                      std::to_string(minor) + " (" + renderer_ + "); OpenGL 3.3 is needed");
  }
  glfwSwapInterval(options.visible ? 1 : 0);
}

GlWindow::~GlWindow() {
  if (window_ != nullptr) glfwDestroyWindow(window_);
  glfwTerminate();
}

void check_gl(const char* where) {
  std::string errors;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%04X", e);
    errors += errors.empty() ? buf : std::string(", ") + buf;
    if (errors.size() > 200) break;
  }
  if (!errors.empty()) throw ViewerError(std::string("view: OpenGL error ") + errors + " " + where);
}

}  // namespace caligo::viewer
