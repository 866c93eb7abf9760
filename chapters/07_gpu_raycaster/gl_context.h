// Chapter 07's OpenGL plumbing (docs/07_gpu_raycaster.md, "Getting a context").
//
// Headless first: an OSMesa context (Mesa's llvmpipe, the GPU pipeline run on the CPU) with a
// core profile, rendering into a framebuffer object; the GLFW window (--window) is opt-in.
// GL entry points come from libOSMesa itself (GL_GLEXT_PROTOTYPES, no loader): Mesa's GLX
// driver, which GLFW loads for the window, dispatches through the same shared libglapi.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <memory>
#include <stdexcept>
#include <string>

struct GlError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// An OSMesa core-profile context, current on this thread while the object lives.
class HeadlessContext {
public:
    // Tries OpenGL 4.5 core, then 3.3 core; throws GlError with a one-line reason.
    HeadlessContext();
    ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// After a context is current: prints "GL_RENDERER ..." with `prefix`, installs the debug
// callback in debug builds, and throws when VR_EXPECT_RENDERER is set and GL_RENDERER does not
// contain it (tests expect llvmpipe: their tolerances are derived for it).
std::string check_renderer(const std::string& prefix, bool print);

// glGetError after a setup step: throws GlError naming the step and the error.
void check_gl(const char* step);

// After attaching a framebuffer's buffers (it bound as GL_FRAMEBUFFER): throws GlError
// "the framebuffer (WHAT, W x H) is incomplete: status 0x...." unless it is complete.
void check_framebuffer_complete(const std::string& what, int width, int height);
