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
    glm::ivec3 last_cell{0};       // max(dims - 2, 0): the last cell's lower corner
    glm::ivec3 corner_offset{0};   // elements to the cell's far corner per axis (0 on a flat axis)

    VoxelGrid(const Volume& volume, const T* data)
        : voxels(data), dims(volume.dims), stride_y(volume.dims.x),
          stride_z(std::ptrdiff_t(volume.dims.x) * volume.dims.y),
          max_position(glm::vec3(volume.dims - 1)),
          last_cell(glm::max(volume.dims - 2, glm::ivec3(0))),
          corner_offset(volume.dims.x > 1 ? 1 : 0, volume.dims.y > 1 ? int(stride_y) : 0,
                        volume.dims.z > 1 ? int(stride_z) : 0) {}

    float at(int i, int j, int k) const { return float(voxels[i + j * stride_y + k * stride_z]); }

    float nearest(glm::vec3 p) const {
        p = glm::clamp(p, glm::vec3(0.0f), max_position);
        return at(int(p.x + 0.5f), int(p.y + 0.5f), int(p.z + 0.5f));
    }

    // Trilinear: the cell's corner i0 = floor(p) (kept one below the last centre so that i0 + 1
    // exists), the weights f = p - i0 (docs/02, eq. 2).  The seven lerps run x, then y, then z.
    // This is the innermost code of every CPU chapter: the strides and the corner offsets are
    // precomputed, and p >= 0 after the clamp, so int() is floor().
    float linear(glm::vec3 p) const {
        p = glm::clamp(p, glm::vec3(0.0f), max_position);
        const int i = std::min(int(p.x), last_cell.x);
        const int j = std::min(int(p.y), last_cell.y);
        const int k = std::min(int(p.z), last_cell.z);
        const float fx = p.x - float(i), fy = p.y - float(j), fz = p.z - float(k);
        const std::ptrdiff_t dx = corner_offset.x, dy = corner_offset.y, dz = corner_offset.z;
        const T* c = voxels + i + j * stride_y + k * stride_z;
        const float c00 = float(c[0]) + fx * (float(c[dx]) - float(c[0]));
        const float c10 = float(c[dy]) + fx * (float(c[dy + dx]) - float(c[dy]));
        const float c01 = float(c[dz]) + fx * (float(c[dz + dx]) - float(c[dz]));
        const float c11 = float(c[dz + dy]) + fx * (float(c[dz + dy + dx]) - float(c[dz + dy]));
        const float c0 = c00 + fy * (c10 - c00);
        const float c1 = c01 + fy * (c11 - c01);
        return c0 + fz * (c1 - c0);
    }

    // Trilinear for the positions march() produces (common/ray_march.h): inside the box up to
    // rounding (about 1e-4 voxel), so the clamp is left out.  Any p > -1 is still read safely:
    // int() truncates towards zero, so a p just below 0 gives cell 0, and min() keeps the far
    // corner inside; the weights then extrapolate by the rounding, harmlessly.  The per-sample
    // code of chapters 02-04; same arithmetic as linear() everywhere inside the box.  In two
    // parts, the cell and the blend, for a caller that needs the cell first (chapter 06 tests
    // its bit, docs/06 eq. 5): the cell is its lower corner floor(p), kept one below the last
    // centre, and that corner's index i + nx (j + ny k); nearest(p) picks one of its corners.
    struct Cell { int i, j, k; std::ptrdiff_t index; };
    // [quote:trilinear] trilinear interpolation: the cell, the weights, seven lerps
    Cell cell_in_box(glm::vec3 p) const {
        const int i = std::min(int(p.x), last_cell.x);
        const int j = std::min(int(p.y), last_cell.y);
        const int k = std::min(int(p.z), last_cell.z);
        return {i, j, k, i + j * stride_y + k * stride_z};
    }
    float linear_in_cell(glm::vec3 p, Cell cell) const {
        const float fx = p.x - float(cell.i), fy = p.y - float(cell.j), fz = p.z - float(cell.k);
        const std::ptrdiff_t dx = corner_offset.x, dy = corner_offset.y, dz = corner_offset.z;
        const T* c = voxels + cell.index;
        const float c00 = float(c[0]) + fx * (float(c[dx]) - float(c[0]));
        const float c10 = float(c[dy]) + fx * (float(c[dy + dx]) - float(c[dy]));
        const float c01 = float(c[dz]) + fx * (float(c[dz + dx]) - float(c[dz]));
        const float c11 = float(c[dz + dy]) + fx * (float(c[dz + dy + dx]) - float(c[dz + dy]));
        const float c0 = c00 + fy * (c10 - c00);
        const float c1 = c01 + fy * (c11 - c01);
        return c0 + fz * (c1 - c0);
    }
    float linear_in_box(glm::vec3 p) const { return linear_in_cell(p, cell_in_box(p)); }
    // [/quote:trilinear]
    std::ptrdiff_t cell_index_in_box(glm::vec3 p) const { return cell_in_box(p).index; }

    float sample(glm::vec3 p, Interpolation interpolation) const {
        return interpolation == Interpolation::linear ? linear(p) : nearest(p);
    }
};
