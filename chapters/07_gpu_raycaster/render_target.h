// Where the raycaster draws (docs/07_gpu_raycaster.md, "Drawing and reading back"): a framebuffer
// object with a float colour buffer, so the composited colour is stored once, unrounded (an RGBA8
// target rounds to 1/255 per write), and a second float buffer with each pixel's sample count.
#pragma once

#include <cstdint>

#include "gl_context.h"
#include "image.h"

class RenderTarget {
public:
    RenderTarget(int width, int height);   // throws GlError if the framebuffer is incomplete
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    void resize(int width, int height);
    void bind() const;                      // as the draw framebuffer, with the viewport set
    Image read_image() const;               // RGBA floats, row 0 at the top
    std::uint64_t read_sample_count() const;
    void blit_to_window(int window_width, int window_height) const;
    int width() const { return width_; }
    int height() const { return height_; }

private:
    void create();
    void destroy();
    int width_ = 0, height_ = 0;
    GLuint framebuffer_ = 0, colour_ = 0, samples_ = 0;
};
