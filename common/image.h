// The image a chapter renders, and writing it (docs/01_rays_and_boxes.md, "Writing the image").
//
// Pixels are RGBA floats, colour premultiplied by alpha, row 0 at the top.  PNG files hold the
// values as they are, quantised to 8 bits (round(v * 255), clamped to [0, 1]); no sRGB curve is
// applied, as in VTK's output.  EXR files hold the floats unchanged, for measuring accuracy.
// Both are written under a temporary name beside the target and renamed, so an interrupted or
// failed write never leaves a half-written image at the target path.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

struct Image {
    int width = 0;
    int height = 0;
    std::vector<glm::vec4> rgba;   // width * height pixels, row-major, row 0 at the top

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h), glm::vec4(0.0f)) {}
    glm::vec4& at(int x, int y) { return rgba[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    const glm::vec4& at(int x, int y) const {
        return rgba[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
};

struct ImageFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Writes .png (8-bit RGB: the background is black, so premultiplied colour is the picture)
// or .exr (float RGBA).  Throws ImageFileError naming the file on failure.
void write_image(const Image& image, const std::string& path);

// Reads any image OpenImageIO reads, as float RGBA (alpha 1 where the file has none).
Image read_image(const std::string& path);
