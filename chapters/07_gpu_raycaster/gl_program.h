// Shader programs from the files under shaders/ (docs/07_gpu_raycaster.md, "The shaders are files").
//
// The directory is the absolute path CMake configures (VR_SHADER_DIR_DEFAULT), never the working
// directory; the environment variable VR_SHADER_DIR overrides it (the tests use this to compile a
// broken copy).  A compile or link error prints the driver's log as FILE:LINE:COL: message and
// throws GlError with the first such line, so the program exits non-zero.
#pragma once

#include <string>
#include <vector>

#include "gl_context.h"

// Where the shader files are read from.
std::string shader_directory();

// Compiles `vertex_file` and `fragment_file` (names relative to the shader directory) with each
// of `defines` ("NAME" or "NAME VALUE") inserted after the #version line, and links them.
GLuint load_program(const std::string& vertex_file, const std::string& fragment_file,
                    const std::vector<std::string>& defines = {});

// The same from source text; `vertex_name` / `fragment_name` label the messages.
GLuint build_program(const std::string& vertex_source, const std::string& vertex_name,
                     const std::string& fragment_source, const std::string& fragment_name,
                     const std::vector<std::string>& defines = {});
