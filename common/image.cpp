#include "image.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "interrupt.h"

namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace

void write_image(const Image& image, const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext != ".png" && ext != ".exr")
        throw ImageFileError(path + ": unsupported image type '" + ext + "' (use .png or .exr)");
    const std::filesystem::path target(path);
    if (target.has_parent_path() && !std::filesystem::is_directory(target.parent_path()))
        throw ImageFileError(path + ": directory " + target.parent_path().string() + " does not exist");

    // Write beside the target under a temporary name with the same extension, then rename:
    // rename() within one directory is atomic, so the target is never half-written.
    const std::string temp = path + ".tmp." + std::to_string(::getpid()) + ext;
    ScopedTempFile guard(temp);   // removed on failure and on SIGINT (common/interrupt.h)

    const bool png = ext == ".png";
    const int channels = png ? 3 : 4;
    auto out = OIIO::ImageOutput::create(temp);
    if (!out) throw ImageFileError(path + ": cannot create writer: " + OIIO::geterror());
    OIIO::ImageSpec spec(image.width, image.height, channels, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    if (!out->open(temp, spec)) throw ImageFileError(path + ": cannot open for writing: " + out->geterror());
    bool ok;
    if (png) {
        std::vector<unsigned char> bytes(std::size_t(image.width) * image.height * 3);
        for (std::size_t i = 0; i < image.rgba.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = std::clamp(image.rgba[i][c], 0.0f, 1.0f);   // NaN -> 0 below
                bytes[3 * i + c] = (v == v) ? (unsigned char)(v * 255.0f + 0.5f) : 0;
            }
        ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    } else {
        ok = out->write_image(OIIO::TypeDesc::FLOAT, image.rgba.data());
    }
    if (!ok) throw ImageFileError(path + ": write failed: " + out->geterror());
    if (!out->close()) throw ImageFileError(path + ": close failed: " + out->geterror());
    std::error_code error;
    std::filesystem::rename(temp, path, error);
    if (error) throw ImageFileError(path + ": cannot rename temporary file: " + error.message());
    guard.release();
}

Image read_image(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw ImageFileError(path + ": cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()))
        throw ImageFileError(path + ": cannot read pixels: " + in->geterror());
    Image image(spec.width, spec.height);
    for (std::size_t i = 0; i < image.rgba.size(); ++i) {
        glm::vec4 p(0.0f, 0.0f, 0.0f, 1.0f);
        for (int c = 0; c < std::min(spec.nchannels, 4); ++c) p[c] = pixels[i * spec.nchannels + c];
        if (spec.nchannels == 1) p = glm::vec4(p.r, p.r, p.r, 1.0f);
        image.rgba[i] = p;
    }
    return image;
}
