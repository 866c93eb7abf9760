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

// The same largest voxel for MIP, as one byte per cell: the cell's level in a grey window
// [lo, hi], rounded up, so that no sample in a cell of level q exceeds upper(q) (docs/06, eq. 8).
// Level 0: nothing above lo (black); levels 1 .. 254 step (hi - lo) / 254 up to hi; level 255:
// above hi.  A ray whose maximum so far is m (or lo, if more) skips a cell of level q <= below(m)
// without interpolating it: none of its samples can beat m.  7 MB for the CT instead of 28 MB
// of floats; the rounding up to a level costs only samples not skipped, never a wrong skip.
struct CellMaxLevels {
    float lo = 0.0f, level_width = 1.0f;
    std::vector<std::uint8_t> levels;

    CellMaxLevels() = default;
    CellMaxLevels(const Volume& volume, float window_lo, float window_hi)
        : lo(window_lo), level_width((window_hi - window_lo) / 254.0f), levels(volume.voxel_count(), 0) {
        const float slack = interpolation_slack(volume);
        for_each_cell_largest_voxel(volume, [&](std::ptrdiff_t cell, float largest) {
            levels[std::size_t(cell)] = std::uint8_t(level_at_or_above(largest + slack));
        });
    }

    // The largest sample a cell of level q can hold (+infinity for level 255).
    float upper(int q) const { return q >= 255 ? INFINITY : lo + float(q) * level_width; }

    // The smallest level q with upper(q) >= v.
    int level_at_or_above(float v) const {
        if (!(v > lo)) return 0;
        int q = int(std::min((v - lo) / level_width, 255.0f));
        while (q < 255 && upper(q) < v) ++q;            // float rounding either way: settle on the exact level
        while (q > 0 && upper(q - 1) >= v) --q;
        return q;
    }

    // The largest level q with upper(q) <= m, for m >= lo: cells at or below it cannot exceed m.
    int below(float m) const {
        int q = int(std::min((m - lo) / level_width, 254.0f));
        while (q < 254 && upper(q + 1) <= m) ++q;
        while (q > 0 && upper(q) > m) --q;
        return q;
    }

    int level(std::ptrdiff_t cell) const { return levels[std::size_t(cell)]; }
};
