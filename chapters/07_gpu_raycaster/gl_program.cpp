#include "gl_program.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

std::string shader_directory() {
    if (const char* from_environment = std::getenv("VR_SHADER_DIR"); from_environment && *from_environment)
        return from_environment;
    return VR_SHADER_DIR_DEFAULT;
}

namespace {

std::string read_shader_file(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw GlError(path + ": cannot read the shader file");
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
}

// Inserts the #defines after the #version line, then "#line 2" so that the driver's line numbers
// are the file's (GLSL 3.30 and later: #line N numbers the next line N).
std::string with_defines(const std::string& source, const std::string& name,
                         const std::vector<std::string>& defines) {
    const std::size_t end_of_version = source.find('\n');
    if (source.compare(0, 8, "#version") != 0 || end_of_version == std::string::npos)
        throw GlError(name + ":1: the first line must be the #version directive");
    std::string out = source.substr(0, end_of_version + 1);
    for (const auto& define : defines) out += "#define " + define + "\n";
    out += "#line 2\n";
    return out + source.substr(end_of_version + 1);
}

// Mesa's log lines read "0:LINE(COL): error: ..."; others "ERROR: 0:LINE: ...".  Each becomes
// "NAME:LINE:COL: ..." (the form compilers and editors understand); the first error is returned.
std::string report_log(const std::string& log, const std::string& name) {
    static const std::regex mesa(R"(^\s*\d+:(\d+)\((\d+)\):\s*(.*)$)");
    static const std::regex other(R"(^\s*(?:ERROR|WARNING):\s*\d+:(\d+):\s*(.*)$)");
    std::istringstream lines(log);
    std::string line, first;
    while (std::getline(lines, line)) {
        if (line.empty()) continue;
        std::smatch m;
        std::string formatted;
        if (std::regex_match(line, m, mesa)) formatted = name + ":" + m[1].str() + ":" + m[2].str() + ": " + m[3].str();
        else if (std::regex_match(line, m, other)) formatted = name + ":" + m[1].str() + ": " + m[2].str();
        else formatted = name + ": " + line;
        std::fprintf(stderr, "%s\n", formatted.c_str());
        if (first.empty() && formatted.find("error") != std::string::npos) first = formatted;
    }
    return first.empty() ? name + ": failed (the driver gave no error line)" : first;
}

GLuint compile_shader(GLenum stage, const std::string& source, const std::string& name) {
    const GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(std::size_t(length > 0 ? length : 1), '\0');
        glGetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
        glDeleteShader(shader);
        throw GlError(report_log(log.c_str(), name));
    }
    return shader;
}

}  // namespace

GLuint build_program(const std::string& vertex_source, const std::string& vertex_name,
                     const std::string& fragment_source, const std::string& fragment_name,
                     const std::vector<std::string>& defines) {
    const GLuint vertex = compile_shader(GL_VERTEX_SHADER, with_defines(vertex_source, vertex_name, defines), vertex_name);
    GLuint fragment = 0;
    try {
        fragment = compile_shader(GL_FRAGMENT_SHADER, with_defines(fragment_source, fragment_name, defines), fragment_name);
    } catch (...) {
        glDeleteShader(vertex);
        throw;
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, vertex);
    glAttachShader(program, fragment);
    glLinkProgram(program);
    glDeleteShader(vertex);
    glDeleteShader(fragment);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::string log(std::size_t(length > 0 ? length : 1), '\0');
        glGetProgramInfoLog(program, GLsizei(log.size()), nullptr, log.data());
        glDeleteProgram(program);
        throw GlError(report_log(log.c_str(), vertex_name + " + " + fragment_name + " (link)"));
    }
    check_gl("building the shader program");
    return program;
}

GLuint load_program(const std::string& vertex_file, const std::string& fragment_file,
                    const std::vector<std::string>& defines) {
    const std::string directory = shader_directory();
    const std::string vertex_path = directory + "/" + vertex_file;
    const std::string fragment_path = directory + "/" + fragment_file;
    return build_program(read_shader_file(vertex_path), vertex_path, read_shader_file(fragment_path),
                         fragment_path, defines);
}
