#pragma once
// The one place render/ includes OpenGL headers: core profile 3.3 entry points through the system's
// GL library (Mesa exports them; GL_GLEXT_PROTOTYPES declares them). Only render/ and ui/ include this.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
