#include "volume_texture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sampler.h"

int max_3d_texture_size() {
    GLint limit = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &limit);
    check_gl("glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE)");
    if (const char* override_limit = std::getenv("VR_MAX_3D_TEXTURE_SIZE"); override_limit && *override_limit) {
        const int requested = std::atoi(override_limit);
        if (requested < 2) throw GlError(std::string("VR_MAX_3D_TEXTURE_SIZE=") + override_limit + " is not an integer >= 2");
        limit = std::min(limit, requested);
    }
    return int(limit);
}

Volume downsample_to_fit(const Volume& volume, int max_side) {
    glm::ivec3 dims = volume.dims;
    for (int axis = 0; axis < 3; ++axis)
        while (dims[axis] > max_side) dims[axis] = dims[axis] / 2 + 1;   // intervals (n - 1) halved, rounded up
    glm::dvec3 spacing = volume.spacing_mm;
    glm::dvec3 voxels_per_texel(1.0);   // old voxel coordinates per new voxel
    for (int axis = 0; axis < 3; ++axis) {
        if (dims[axis] == volume.dims[axis] || dims[axis] < 2) continue;
        voxels_per_texel[axis] = double(volume.dims[axis] - 1) / double(dims[axis] - 1);
        spacing[axis] = volume.spacing_mm[axis] * voxels_per_texel[axis];   // same box: (n-1) s = (m-1) s'
    }
    Volume out = make_volume(volume.name, dims, spacing, VoxelType::float32);
    float* voxels = out.voxels<float>();
    visit_voxels(volume, [&](const auto* data) {
        using T = std::remove_const_t<std::remove_pointer_t<decltype(data)>>;
        const VoxelGrid<T> grid(volume, data);
        for (int k = 0; k < dims.z; ++k)
            for (int j = 0; j < dims.y; ++j)
                for (int i = 0; i < dims.x; ++i)
                    voxels[out.index(i, j, k)] =
                        grid.linear(glm::vec3(glm::dvec3(i, j, k) * voxels_per_texel));
    });
    out.update_value_range();
    return out;
}

namespace {

// The voxels as the texture's texels: integers shifted to unsigned (t = (v - offset) / max).
template <class Out, class In>
std::vector<Out> shifted(const In* voxels, std::size_t count, int shift) {
    std::vector<Out> out(count);
    for (std::size_t i = 0; i < count; ++i) out[i] = Out(int(voxels[i]) + shift);
    return out;
}

}  // namespace

VolumeTexture upload_volume_texture(const Volume& original, TextureFormat format) {
    // ---- fit the limit: GL_MAX_3D_TEXTURE_SIZE per axis (pitfalls.md 7) ---------------------------
    const int limit = max_3d_texture_size();
    const bool too_big = original.dims.x > limit || original.dims.y > limit || original.dims.z > limit;
    Volume resampled;
    if (too_big) {
        resampled = downsample_to_fit(original, limit);
        std::printf("ch07: %s is %d x %d x %d voxels, over GL_MAX_3D_TEXTURE_SIZE %d: downsampled to "
                    "%d x %d x %d (spacing %.4g x %.4g x %.4g mm) for the 3D texture\n",
                    original.name.c_str(), original.dims.x, original.dims.y, original.dims.z, limit,
                    resampled.dims.x, resampled.dims.y, resampled.dims.z, resampled.spacing_mm.x,
                    resampled.spacing_mm.y, resampled.spacing_mm.z);
    }
    const Volume& volume = too_big ? resampled : original;

    // ---- choose the format: normalised integers or float, never an integer format ------------------
    VolumeTexture out;
    out.dims = volume.dims;
    out.spacing_mm = volume.spacing_mm;
    GLenum internal_format = GL_R32F, type = GL_FLOAT;
    std::vector<std::uint8_t> texels8;
    std::vector<std::uint16_t> texels16;
    std::vector<float> texels32;
    const void* texels = volume.bytes.data();
    const std::size_t count = volume.voxel_count();
    if (format == TextureFormat::r32f && volume.type != VoxelType::float32) {
        texels32.resize(count);
        visit_voxels(volume, [&](const auto* v) { for (std::size_t i = 0; i < count; ++i) texels32[i] = float(v[i]); });
        texels = texels32.data();
    } else {
        switch (volume.type) {
        case VoxelType::uint8:    // GL_R8 reads v / 255
            internal_format = GL_R8; type = GL_UNSIGNED_BYTE; out.value_scale = 255.0f; break;
        case VoxelType::int8:     // shifted by 128 to unsigned
            texels8 = shifted<std::uint8_t>(volume.voxels<std::int8_t>(), count, 128);
            texels = texels8.data();
            internal_format = GL_R8; type = GL_UNSIGNED_BYTE; out.value_scale = 255.0f; out.value_offset = -128.0f; break;
        case VoxelType::uint16:   // GL_R16 reads v / 65535
            internal_format = GL_R16; type = GL_UNSIGNED_SHORT; out.value_scale = 65535.0f; break;
        case VoxelType::int16:    // shifted by 32768 to unsigned: every int16 value is exact
            texels16 = shifted<std::uint16_t>(volume.voxels<std::int16_t>(), count, 32768);
            texels = texels16.data();
            internal_format = GL_R16; type = GL_UNSIGNED_SHORT; out.value_scale = 65535.0f; out.value_offset = -32768.0f; break;
        case VoxelType::float32:
            break;
        }
    }
    out.cells = MacroCells(volume, kCellVoxels);   // per cell the value range, for empty-space skipping

    out.format_name = internal_format == GL_R8 ? "GL_R8" : internal_format == GL_R16 ? "GL_R16" : "GL_R32F";

    // ---- upload: x fastest, as in memory; tightly packed rows -------------------------------------
    glGenTextures(1, &out.texture);
    glBindTexture(GL_TEXTURE_3D, out.texture);
    glTexStorage3D(GL_TEXTURE_3D, 1, internal_format, volume.dims.x, volume.dims.y, volume.dims.z);
    check_gl("glTexStorage3D (the volume texture)");
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);   // rows of odd byte length (pitfalls.md 5)
    glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, 0, volume.dims.x, volume.dims.y, volume.dims.z, GL_RED, type, texels);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);   // no mipmaps: set it anyway
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    check_gl("uploading the volume texture");
    return out;
}

GLuint upload_cell_texture(const VolumeTexture& volume, const TransferTable* table, bool skip, GLuint texture) {
    const MacroCells& cells = volume.cells;
    std::vector<float> texels(cells.count(), table ? 1.0f : 3.0e38f);   // "never skip"
    if (skip && table) {
        const std::vector<std::uint8_t> visible = visible_cells(cells, *table);
        for (std::size_t c = 0; c < texels.size(); ++c) texels[c] = visible[c] ? 1.0f : 0.0f;
    } else if (skip) {   // MIP: an upper bound of any sample in the cell, rounding included
        for (std::size_t c = 0; c < texels.size(); ++c) texels[c] = rounded_up(cells.value_max[c]);
    }
    if (texture == 0) {
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_3D, texture);
        glTexStorage3D(GL_TEXTURE_3D, 1, GL_R32F, cells.dims.x, cells.dims.y, cells.dims.z);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        check_gl("glTexStorage3D (the macro-cell texture)");
    }
    glBindTexture(GL_TEXTURE_3D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, 0, cells.dims.x, cells.dims.y, cells.dims.z, GL_RED, GL_FLOAT,
                    texels.data());
    check_gl("uploading the macro-cell texture");
    return texture;
}

GLuint upload_transfer_texture(const TransferTable& table, GLuint texture) {
    if (texture == 0) {
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_1D, texture);
        glTexStorage1D(GL_TEXTURE_1D, 1, GL_RGBA32F, GLsizei(table.rgba.size()));
        glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        check_gl("glTexStorage1D (the transfer-function texture)");
    }
    glBindTexture(GL_TEXTURE_1D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage1D(GL_TEXTURE_1D, 0, 0, GLsizei(table.rgba.size()), GL_RGBA, GL_FLOAT, table.rgba.data());
    check_gl("uploading the transfer-function texture");
    return texture;
}
