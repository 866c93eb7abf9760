// The one volume type every chapter uses (docs/01_rays_and_boxes.md, "The volume").
//
// Conventions, used unchanged by every chapter, the loader and the GPU chapter:
//  * Voxels are stored in their file type (a 16-bit CT stays 2 bytes a voxel), x fastest:
//    voxel (i, j, k) is element i + dims.x * (j + dims.y * k).
//  * Voxel (i, j, k) has its centre at world position (i, j, k) * spacing_mm, in millimetres.
//    So the volume's bounds run from the first voxel centre to the last:
//    [0, (dims - 1) * spacing_mm], and trilinear interpolation is defined everywhere inside.
//    (This is VTK's convention, so both renderers see the same box.)
//  * Float data: NaN voxels are stored as the smallest finite value of the volume ("empty"),
//    +inf as the largest and -inf as the smallest; the loader counts and reports them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

enum class VoxelType { uint8, int8, uint16, int16, float32 };

const char* voxel_type_name(VoxelType type);
std::size_t voxel_type_bytes(VoxelType type);

struct Volume {
    std::string name;                      // file path or built-in spec, for messages
    glm::ivec3 dims{0};                    // voxels along x, y, z
    glm::dvec3 spacing_mm{1.0};            // distance between voxel centres, mm
    VoxelType type = VoxelType::uint8;     // type of every voxel in `bytes`
    std::vector<unsigned char> bytes;      // dims.x*dims.y*dims.z voxels, native byte order
    float value_min = 0.0f;                // smallest voxel value
    float value_max = 0.0f;                // largest voxel value

    std::size_t voxel_count() const {
        return std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z);
    }
    std::size_t index(int i, int j, int k) const {
        return std::size_t(i) + std::size_t(dims.x) * (std::size_t(j) + std::size_t(dims.y) * k);
    }
    glm::dvec3 bounds_min_mm() const { return glm::dvec3(0.0); }
    glm::dvec3 bounds_max_mm() const { return glm::dvec3(dims - 1) * spacing_mm; }

    // One voxel's value as float (slow path: a switch per call; inner loops use visit_voxels).
    float value(int i, int j, int k) const;

    template <class T> const T* voxels() const { return reinterpret_cast<const T*>(bytes.data()); }
    template <class T> T* voxels() { return reinterpret_cast<T*>(bytes.data()); }

    // Recompute value_min / value_max from the voxels.
    void update_value_range();
};

// Calls f(const T* voxels) with the voxel array in its stored type, so a chapter's inner loop
// is compiled once per type and never switches per sample.
template <class F>
decltype(auto) visit_voxels(const Volume& volume, F&& f) {
    switch (volume.type) {
    case VoxelType::uint8: return f(volume.voxels<std::uint8_t>());
    case VoxelType::int8: return f(volume.voxels<std::int8_t>());
    case VoxelType::uint16: return f(volume.voxels<std::uint16_t>());
    case VoxelType::int16: return f(volume.voxels<std::int16_t>());
    case VoxelType::float32: break;
    }
    return f(volume.voxels<float>());
}

// Makes an empty volume of the given shape with all voxels zero.
Volume make_volume(std::string name, glm::ivec3 dims, glm::dvec3 spacing_mm, VoxelType type);
