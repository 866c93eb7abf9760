#include "render_target.h"

#include <cstdio>
#include <string>
#include <vector>

RenderTarget::RenderTarget(int width, int height) : width_(width), height_(height) { create(); }

RenderTarget::~RenderTarget() { destroy(); }

void RenderTarget::create() {
    glGenFramebuffers(1, &framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glGenRenderbuffers(1, &colour_);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    glGenRenderbuffers(1, &samples_);
    glBindRenderbuffer(GL_RENDERBUFFER, samples_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_R32F, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, samples_);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, buffers);
    check_gl("creating the framebuffer");
    check_framebuffer_complete("RGBA32F + R32F", width_, height_);
}

void RenderTarget::destroy() {
    if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
    if (colour_) glDeleteRenderbuffers(1, &colour_);
    if (samples_) glDeleteRenderbuffers(1, &samples_);
    framebuffer_ = colour_ = samples_ = 0;
}

void RenderTarget::resize(int width, int height) {
    if (width == width_ && height == height_) return;
    destroy();
    width_ = width;
    height_ = height;
    create();
}

void RenderTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width_, height_);
}

Image RenderTarget::read_image() const {
    // GL's rows run bottom-up; the Image's row 0 is the top.  Tightly packed (PACK_ALIGNMENT 1).
    std::vector<float> pixels(std::size_t(width_) * std::size_t(height_) * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, pixels.data());
    check_gl("glReadPixels (colour)");
    Image image(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            const float* p = &pixels[(std::size_t(height_ - 1 - y) * std::size_t(width_) + std::size_t(x)) * 4];
            image.at(x, y) = glm::vec4(p[0], p[1], p[2], p[3]);
        }
    return image;
}

std::uint64_t RenderTarget::read_sample_count() const {
    std::vector<float> counts(std::size_t(width_) * std::size_t(height_));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RED, GL_FLOAT, counts.data());
    check_gl("glReadPixels (sample counts)");
    std::uint64_t total = 0;
    for (float c : counts) total += std::uint64_t(c);   // exact: counts < 2^24
    return total;
}

void RenderTarget::blit_to_window(int window_width, int window_height) const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, window_width, window_height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}
