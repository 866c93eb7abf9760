// The largest voxel of every cell: what no sample inside the cell can exceed
// (docs/02_sampling.md, "A faster MIP"; docs/04_front_to_back.md, eq. 6).
//
// Cell (i, j, k) is the box between the voxel centres (i..i+1, j..j+1, k..k+1), indexed like its
// lower corner, i + nx (j + ny k), the index VoxelGrid::cell_index_in_box gives a position.
// Trilinear interpolation is a weighted mean of the cell's eight voxels with weights >= 0 that
// sum to 1, and nearest picks one of them, so a sample is never above the cell's largest voxel
// (up to rounding: interpolation_slack).  Chapter 02's MIP skips a sample whose cell cannot beat
// the maximum so far; chapter 04 skips a sample whose cell the transfer function cannot see.
// Both leave the image exactly as it was.  Made once per volume, one float per voxel.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sampler.h"
#include "volume.h"

// Calls visit(cell, largest) for every cell a sample can be in (lower corners 0 .. last_cell, the
// index VoxelGrid::cell_index_in_box gives), with the largest of its eight voxels.
template <class Visit>
void for_each_cell_largest_voxel(const Volume& volume, Visit&& visit) {
    visit_voxels(volume, [&](const auto* voxels) {
        const VoxelGrid grid(volume, voxels);
        const std::ptrdiff_t dx = grid.corner_offset.x, dy = grid.corner_offset.y, dz = grid.corner_offset.z;
        for (int k = 0; k <= grid.last_cell.z; ++k)
            for (int j = 0; j <= grid.last_cell.y; ++j)
                for (int i = 0; i <= grid.last_cell.x; ++i) {
                    const std::ptrdiff_t index = i + j * grid.stride_y + k * grid.stride_z;
                    const auto* c = voxels + index;
                    visit(index, float(std::max({c[0], c[dx], c[dy], c[dy + dx], c[dz], c[dz + dx], c[dz + dy],
                                                 c[dz + dy + dx]})));
                }
    });
}

inline std::vector<float> largest_voxel_per_cell(const Volume& volume) {
    std::vector<float> cell_max(volume.voxel_count(), 0.0f);
    for_each_cell_largest_voxel(volume, [&](std::ptrdiff_t cell, float largest) { cell_max[std::size_t(cell)] = largest; });
    return cell_max;
}

// How far float rounding can carry an interpolated sample above its cell's largest voxel: each of
// the three levels of lerps in VoxelGrid::linear_in_box rounds by at most about u (|v| + range),
// u = 2^-24; 1e-6 (|min| + |max|) is four times that, and still tiny (0.004 HU on the CT).
inline float interpolation_slack(const Volume& volume) {
    return 1e-6f * (std::abs(volume.value_min) + std::abs(volume.value_max));
}

// The same test for one transfer function, as one bit per cell: may a sample in the cell be
// visible, that is, is its largest voxel at or above the table's invisible_below (chapter 04's
// test, docs/04 eq. 6)?  A bit instead of a float: 0.9 MB for the CT instead of 28 MB, small
// enough to stay in the cache beside the voxels (docs/06, eq. 5).
// Cells on the far faces (index dims - 1 on some axis) are never a sample's cell and stay 0.
struct VisibleCellBits {
    std::vector<std::uint64_t> words;

    VisibleCellBits() = default;
    VisibleCellBits(const Volume& volume, float invisible_below) : words((volume.voxel_count() + 63) / 64, 0) {
        for_each_cell_largest_voxel(volume, [&](std::ptrdiff_t cell, float largest) {
            if (!(largest < invisible_below)) words[std::size_t(cell) >> 6] |= std::uint64_t(1) << (cell & 63);
        });
    }

    bool may_show(std::ptrdiff_t cell) const { return (words[std::size_t(cell) >> 6] >> (cell & 63)) & 1u; }
};
