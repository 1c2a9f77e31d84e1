// The viewer's OpenGL objects made one way: programs from the built-in shaders (shaders.hpp),
// 2D textures, framebuffers over a texture. Failures are ViewerErrors naming what failed.
#pragma once

#include <string_view>

#include "gl.hpp"

namespace caligo::viewer {

// The program of two built-in shaders, e.g. ("fullscreen.vert", "surfaces.frag"), with the
// compiler's or linker's log in the error.
GLuint build_program(std::string_view vertex, std::string_view fragment);

// A w × h texture of `internal` format (no data), edges clamped; `filter` for both min and mag.
GLuint make_texture_2d(GLint internal, int w, int h, GLenum format, GLenum type,
                       GLint filter = GL_NEAREST);

// A framebuffer drawing into `texture`; ViewerError when the GL cannot render into its format.
GLuint framebuffer_of(GLuint texture);

}  // namespace caligo::viewer
