// Reading the volume between voxel centres (docs/02_sampling.md, "Reconstruction").
//
// Positions are in voxel coordinates: p = p_mm / spacing_mm, so voxel (i, j, k)'s centre is
// at p = (i, j, k) (common/volume.h).  Nearest takes the closest voxel centre; linear is
// trilinear interpolation between the eight centres around p.  Both clamp p to the volume,
// so no position, however a ray's rounding places it, can read outside the array.
#pragma once

#include <algorithm>
#include <cstddef>

#include <glm/glm.hpp>

#include "volume.h"

enum class Interpolation { nearest, linear };

template <class T>
struct VoxelGrid {
    const T* voxels = nullptr;
    glm::ivec3 dims{0};
    std::ptrdiff_t stride_y = 0;   // elements between (i, j, k) and (i, j + 1, k)
    std::ptrdiff_t stride_z = 0;   // elements between (i, j, k) and (i, j, k + 1)
    glm::vec3 max_position{0.0f};  // dims - 1: the last voxel centre

    VoxelGrid(const Volume& volume, const T* data)
        : voxels(data), dims(volume.dims), stride_y(volume.dims.x),
          stride_z(std::ptrdiff_t(volume.dims.x) * volume.dims.y),
          max_position(glm::vec3(volume.dims - 1)) {}

    float at(int i, int j, int k) const { return float(voxels[i + j * stride_y + k * stride_z]); }

    float nearest(glm::vec3 p) const {
        p = glm::clamp(p, glm::vec3(0.0f), max_position);
        return at(int(p.x + 0.5f), int(p.y + 0.5f), int(p.z + 0.5f));
    }

    // Trilinear: the cell's corner i0 = floor(p) (kept one below the last centre so that i0 + 1
    // exists), the weights f = p - i0 (docs/02, eq. 1).
    float linear(glm::vec3 p) const {
        p = glm::clamp(p, glm::vec3(0.0f), max_position);
        const int i = std::min(int(p.x), std::max(dims.x - 2, 0));
        const int j = std::min(int(p.y), std::max(dims.y - 2, 0));
        const int k = std::min(int(p.z), std::max(dims.z - 2, 0));
        const float fx = p.x - float(i), fy = p.y - float(j), fz = p.z - float(k);
        const std::ptrdiff_t dx = dims.x > 1, dy = dims.y > 1 ? stride_y : 0, dz = dims.z > 1 ? stride_z : 0;
        const T* c = voxels + i + j * stride_y + k * stride_z;
        const float c00 = float(c[0]) + fx * (float(c[dx]) - float(c[0]));
        const float c10 = float(c[dy]) + fx * (float(c[dy + dx]) - float(c[dy]));
        const float c01 = float(c[dz]) + fx * (float(c[dz + dx]) - float(c[dz]));
        const float c11 = float(c[dz + dy]) + fx * (float(c[dz + dy + dx]) - float(c[dz + dy]));
        const float c0 = c00 + fy * (c10 - c00);
        const float c1 = c01 + fy * (c11 - c01);
        return c0 + fz * (c1 - c0);
    }

    float sample(glm::vec3 p, Interpolation interpolation) const {
        return interpolation == Interpolation::linear ? linear(p) : nearest(p);
    }
};
