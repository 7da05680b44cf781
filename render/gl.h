// The OpenGL 3.3 core API for render/ and the editor. Prototypes come from Khronos'
// glcorearb.h; libGL (glvnd) exports every core entry point, so no loader is needed on Mesa.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
