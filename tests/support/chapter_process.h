// Running a chapter's program from a test and reading back what it wrote (tests/ch02 .. ch04).
//
// The chapter tests check the programs students run, not a copy of their loops: they call the
// executable with options, have it write a float EXR (common/image.h), and compare the pixels
// with the ground truth (tests/support/ground_truth.h).  Each test passes the program's path as
// a compile definition (see tests/ch02/CMakeLists.txt).
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "image.h"

struct ProgramResult {
    int exit_code = -1;
    std::string output;   // stdout and stderr together
};

inline std::string shell_quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// Runs `program args...` and returns its exit code and its output.
inline ProgramResult run_program(const std::string& program, const std::vector<std::string>& args) {
    std::string command = shell_quoted(program);
    for (const std::string& a : args) command += " " + shell_quoted(a);
    command += " 2>&1";
    ProgramResult result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) throw std::runtime_error("cannot run " + command);
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

// A fresh path under the build tree for a test's output file (unique per process and name).
inline std::string test_output_path(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::path(VR_BINARY_DIR) / "test_out";
    std::filesystem::create_directories(dir);
    const std::filesystem::path path = dir / (std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove(path);
    return path.string();
}

// Runs the program with `args --out NAME.exr` and returns the float image; throws with the
// program's output when it fails.
inline Image render_exr(const std::string& program, std::vector<std::string> args, const std::string& name,
                        std::string* output = nullptr) {
    const std::string path = test_output_path(name + ".exr");
    args.push_back("--out");
    args.push_back(path);
    const ProgramResult result = run_program(program, args);
    if (output) *output = result.output;
    if (result.exit_code != 0) throw std::runtime_error(program + " failed: " + result.output);
    Image image = read_image(path);
    std::filesystem::remove(path);
    return image;
}
