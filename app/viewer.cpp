#include "app/viewer.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "render/camera.h"
#include "render/gl.h"
#include "render/mesh_renderer.h"

namespace prismcad::app {
namespace {

struct ViewState {
  render::OrbitCamera camera;
  Box3d box;
  bool wireframe = false;
  double last_x = 0, last_y = 0;
  int dragging = -1;  // GLFW mouse button held, or -1
};

void on_mouse_button(GLFWwindow* w, int button, int action, int) {
  auto* s = static_cast<ViewState*>(glfwGetWindowUserPointer(w));
  if (action == GLFW_PRESS) {
    s->dragging = button;
    glfwGetCursorPos(w, &s->last_x, &s->last_y);
  } else if (action == GLFW_RELEASE && s->dragging == button) {
    s->dragging = -1;
  }
}

void on_cursor(GLFWwindow* w, double x, double y) {
  auto* s = static_cast<ViewState*>(glfwGetWindowUserPointer(w));
  double dx = x - s->last_x, dy = y - s->last_y;
  s->last_x = x;
  s->last_y = y;
  if (s->dragging == GLFW_MOUSE_BUTTON_LEFT) {
    s->camera.orbit(dx, dy);
  } else if (s->dragging == GLFW_MOUSE_BUTTON_RIGHT || s->dragging == GLFW_MOUSE_BUTTON_MIDDLE) {
    int h = 1;
    glfwGetWindowSize(w, nullptr, &h);
    s->camera.pan(dx, dy, h);
  }
}

void on_scroll(GLFWwindow* w, double, double yoff) {
  static_cast<ViewState*>(glfwGetWindowUserPointer(w))->camera.zoom(yoff);
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS) return;
  auto* s = static_cast<ViewState*>(glfwGetWindowUserPointer(w));
  if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, 1);
  if (key == GLFW_KEY_F) s->camera.fit(s->box);
  if (key == GLFW_KEY_W) s->wireframe = !s->wireframe;
}

}  // namespace

Status run_viewer(const TriMesh& mesh, const ViewerOptions& options) {
  if (!glfwInit()) return Error(ErrorKind::Generic, "cannot start the window system (no display?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  GLFWwindow* win = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!win) {
    glfwTerminate();
    return Error(ErrorKind::Generic, "cannot open an OpenGL 3.3 core window");
  }
  glfwMakeContextCurrent(win);
  glfwSwapInterval(1);

  ViewState state;
  state.box = mesh_bounds(mesh);
  state.camera.fit(state.box);
  glfwSetWindowUserPointer(win, &state);
  glfwSetMouseButtonCallback(win, on_mouse_button);
  glfwSetCursorPosCallback(win, on_cursor);
  glfwSetScrollCallback(win, on_scroll);
  glfwSetKeyCallback(win, on_key);

  Status result;
  {
    render::MeshRenderer renderer;
    if (auto st = renderer.init(); !st) {
      result = st;
    } else {
      renderer.upload(mesh);
      glEnable(GL_DEPTH_TEST);
      glEnable(GL_MULTISAMPLE);
      for (int frame = 0; !glfwWindowShouldClose(win) && frame != options.max_frames; ++frame) {
        int fw = 1, fh = 1;
        glfwGetFramebufferSize(win, &fw, &fh);
        glViewport(0, 0, fw, fh);
        glClearColor(0.16f, 0.17f, 0.19f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        render::DrawStyle style;
        style.wireframe = state.wireframe;
        renderer.draw(state.camera.view(), state.camera.projection(double(fw) / std::max(1, fh)), style);
        glfwSwapBuffers(win);
        glfwPollEvents();
      }
    }
  }
  glfwDestroyWindow(win);
  glfwTerminate();
  return result;
}

}  // namespace prismcad::app
