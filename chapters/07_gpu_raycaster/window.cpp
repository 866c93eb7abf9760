#include "window.h"

#include <cstdio>

#include <GLFW/glfw3.h>

#include "gl_context.h"

struct AppWindow::Impl {
    GLFWwindow* window = nullptr;
    WindowInput input;                 // filled by the callbacks, handed out by poll()
    bool dragging = false;
    double last_x = 0.0, last_y = 0.0;
};

namespace {

void print_glfw_error(int code, const char* message) {
    std::fprintf(stderr, "GLFW error 0x%x: %s\n", code, message);
}

AppWindow::Impl& state(GLFWwindow* window) {
    return *static_cast<AppWindow::Impl*>(glfwGetWindowUserPointer(window));
}

}  // namespace

AppWindow::AppWindow(int width, int height, const std::string& title) : impl_(std::make_unique<Impl>()) {
    glfwSetErrorCallback(print_glfw_error);
    if (!glfwInit())
        throw GlError("--window: GLFW could not start (no X display? run under xvfb-run, or leave "
                      "out --window to render headless)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_DEPTH_BITS, 0);
    glfwWindowHint(GLFW_STENCIL_BITS, 0);
    impl_->window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!impl_->window) {
        glfwTerminate();
        throw GlError("--window: GLFW could not open a window with an OpenGL 3.3 core context");
    }
    glfwMakeContextCurrent(impl_->window);
    glfwSwapInterval(0);   // no vsync: the title shows the raycaster's own time
    glfwSetWindowUserPointer(impl_->window, impl_.get());
    glfwSetMouseButtonCallback(impl_->window, [](GLFWwindow* w, int button, int action, int) {
        if (button != GLFW_MOUSE_BUTTON_LEFT) return;
        Impl& s = state(w);
        s.dragging = action == GLFW_PRESS;
        glfwGetCursorPos(w, &s.last_x, &s.last_y);
    });
    glfwSetCursorPosCallback(impl_->window, [](GLFWwindow* w, double x, double y) {
        Impl& s = state(w);
        if (s.dragging) {
            s.input.drag_x += x - s.last_x;
            s.input.drag_y += y - s.last_y;
        }
        s.last_x = x;
        s.last_y = y;
    });
    glfwSetScrollCallback(impl_->window, [](GLFWwindow* w, double, double y) { state(w).input.scroll += y; });
    glfwSetKeyCallback(impl_->window, [](GLFWwindow* w, int key, int, int action, int) {
        if (action == GLFW_PRESS) state(w).input.keys.push_back(key);
    });
}

AppWindow::~AppWindow() {
    if (impl_->window) glfwDestroyWindow(impl_->window);
    glfwTerminate();
}

bool AppWindow::should_close() const { return glfwWindowShouldClose(impl_->window); }

void AppWindow::close() { glfwSetWindowShouldClose(impl_->window, GLFW_TRUE); }

WindowInput AppWindow::poll() {
    glfwPollEvents();
    WindowInput out = std::move(impl_->input);
    impl_->input = WindowInput{};
    return out;
}

void AppWindow::framebuffer_size(int& width, int& height) const {
    glfwGetFramebufferSize(impl_->window, &width, &height);
}

void AppWindow::set_title(const std::string& title) { glfwSetWindowTitle(impl_->window, title.c_str()); }

void AppWindow::swap_buffers() { glfwSwapBuffers(impl_->window); }
