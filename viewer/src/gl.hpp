// OpenGL 3.3 core entry points, as the system's libGL exports them (Mesa's and every vendor's
// through libglvnd); the viewer asks GLFW for a 3.3 core context before calling any of them.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
