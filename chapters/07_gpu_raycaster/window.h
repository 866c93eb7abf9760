// The interactive window (--window; docs/07_gpu_raycaster.md, "The window"): GLFW, an OpenGL 3.3
// core context, and the input since the last frame.  What the input does is main.cpp's business.
#pragma once

#include <memory>
#include <string>
#include <vector>

struct WindowInput {
    double drag_x = 0.0, drag_y = 0.0;   // mouse movement with the left button held, pixels
    double scroll = 0.0;                 // wheel clicks, + away from the user
    std::vector<int> keys;               // GLFW key codes pressed (not repeats), in order
};

class AppWindow {
public:
    // Opens the window with its context current; throws GlError with a one-line reason
    // (no display, no 3.3 core context).
    AppWindow(int width, int height, const std::string& title);
    ~AppWindow();
    AppWindow(const AppWindow&) = delete;
    AppWindow& operator=(const AppWindow&) = delete;

    bool should_close() const;
    void close();
    WindowInput poll();                               // processes events; input since the last poll
    void framebuffer_size(int& width, int& height) const;
    void set_title(const std::string& title);
    void swap_buffers();

    struct Impl;   // GLFW's window and the input its callbacks collect (window.cpp)

private:
    std::unique_ptr<Impl> impl_;
};
