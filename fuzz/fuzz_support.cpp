#include "fuzz_support.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

void remove_scratch_dir() {
    std::error_code ignored;
    fs::remove_all(scratch_dir(), ignored);
}

[[noreturn]] void broken(const std::string& path, const char* what) {
    std::fprintf(stderr, "fuzz: %s read, but %s\n", path.c_str(), what);
    std::abort();
}

}  // namespace

const std::string& scratch_dir() {
    static const std::string dir = [] {
        std::error_code ec;
        const fs::path base = fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
        const fs::path d = base / ("vr_fuzz_" + std::to_string(::getpid()));
        fs::remove_all(d, ec);
        fs::create_directories(d);
        return d.string();
    }();
    // Registered after `dir` is built, so it runs before `dir` is destroyed at exit.
    static const bool removed_at_exit = std::atexit(remove_scratch_dir) == 0;
    (void)removed_at_exit;
    return dir;
}

std::string write_scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::string path = (fs::path(scratch_dir()) / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    out.close();
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
    return path;
}

void read_volume_or_refuse(const std::string& path) {
    VolumeLimits limits;
    limits.max_bytes = kFuzzMaxVolumeBytes;
    Volume volume;
    try {
        volume = read_volume_file(path, limits);
    } catch (const VolumeFileError&) {
        return;   // refused: the expected outcome for a bad file
    }
    // Read: the promises of common/volume.h must hold.
    if (volume.dims.x <= 0 || volume.dims.y <= 0 || volume.dims.z <= 0) broken(path, "a size is not positive");
    if (volume.bytes.size() != volume.voxel_count() * voxel_type_bytes(volume.type))
        broken(path, "its bytes do not match sizes x type");
    if (volume.bytes.size() > kFuzzMaxVolumeBytes) broken(path, "it is larger than the limit");
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(volume.spacing_mm[a]) || !(volume.spacing_mm[a] > 0.0))
            broken(path, "a spacing is not finite and positive");
    // The chapters work in float: the box must be a finite, non-flat box there too.
    const glm::vec3 box(volume.bounds_max_mm());
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(box[a]) || !(box[a] > 0.0f)) broken(path, "its box is flat or infinite in float");
    if (!std::isfinite(volume.value_min) || !std::isfinite(volume.value_max) || volume.value_min > volume.value_max)
        broken(path, "its value range is not finite and ordered");
    if (volume.name != path) broken(path, "its name is not the path");
}
