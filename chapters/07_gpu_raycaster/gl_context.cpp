#include "gl_context.h"

#include <GL/osmesa.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

struct HeadlessContext::Impl {
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer = std::vector<unsigned char>(4);   // 1 x 1 RGBA: we draw into an FBO
};

HeadlessContext::HeadlessContext() : impl_(std::make_unique<Impl>()) {
    // Core profile, newest first: 4.5 (Mesa's llvmpipe), then 3.3 (what the shaders need).
    const int versions[][2] = {{4, 5}, {3, 3}};
    for (const auto& version : versions) {
        const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
                                  OSMESA_STENCIL_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION, version[0],
                                  OSMESA_CONTEXT_MINOR_VERSION, version[1], 0};
        impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
        if (impl_->context) break;
    }
    if (!impl_->context)
        throw GlError("OSMesa: could not create an OpenGL 3.3 (or 4.5) core-profile context "
                      "(is libosmesa6 Mesa's gallium build?)");
    if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
        OSMesaDestroyContext(impl_->context);
        throw GlError("OSMesa: could not make the context current");
    }
}

HeadlessContext::~HeadlessContext() {
    if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

namespace {

const char* gl_error_name(GLenum error) {
    switch (error) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "unknown GL error";
    }
}

#ifndef NDEBUG
void GLAPIENTRY print_debug_message(GLenum, GLenum type, GLuint, GLenum severity, GLsizei,
                                    const GLchar* message, const void*) {
    if (type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH)
        std::fprintf(stderr, "GL debug: %s\n", message);
}
#endif

}  // namespace

void check_gl(const char* step) {
    const GLenum error = glGetError();
    if (error == GL_NO_ERROR) return;
    while (glGetError() != GL_NO_ERROR) {}   // clear any further flags
    throw GlError(std::string(step) + ": " + gl_error_name(error));
}

void check_framebuffer_complete(const std::string& what, int width, int height) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status == GL_FRAMEBUFFER_COMPLETE) return;
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", status);
    throw GlError("the framebuffer (" + what + ", " + std::to_string(width) + " x " + std::to_string(height) +
                  ") is incomplete: status " + code);
}

std::string check_renderer(const std::string& prefix, bool print) {
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    if (!renderer || !version)
        throw GlError("no current OpenGL context answers glGetString (a non-Mesa GL driver? this "
                      "build calls GL through libOSMesa's entry points)");
    if (print) std::printf("%sGL_RENDERER %s, GL_VERSION %s\n", prefix.c_str(), renderer, version);
    if (const char* expected = std::getenv("VR_EXPECT_RENDERER"); expected && *expected) {
        if (std::string(renderer).find(expected) == std::string::npos)
            throw GlError(std::string("VR_EXPECT_RENDERER=") + expected + " but GL_RENDERER is '" +
                          renderer + "': the tolerances of these tests are derived for " + expected);
    }
#ifndef NDEBUG
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor >= 43) {   // glDebugMessageCallback is core from 4.3
        glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        glDebugMessageCallback(print_debug_message, nullptr);
    }
#endif
    check_gl("checking the renderer");
    return renderer;
}
