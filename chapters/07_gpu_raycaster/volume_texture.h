// The volume and the transfer function as textures (docs/07_gpu_raycaster.md, "The volume as a
// 3D texture" and "The transfer function as a 1D texture").
//
//  * Integer voxels go to a *normalised* texture (GL_R8 / GL_R16, read as t in [0, 1]) and the
//    shader maps back: value = t * value_scale + value_offset.  Never GL_R16UI with GL_LINEAR:
//    integer textures must use NEAREST filtering, and an incomplete texture samples as black.
//  * Float voxels go to GL_R32F unchanged.
//  * Rows are tightly packed: GL_UNPACK_ALIGNMENT 1 (the default 4 skews odd widths).
//  * One mip level (glTexStorage3D), LINEAR filtering, CLAMP_TO_EDGE; voxel position p (voxel
//    coordinates) is read at texture coordinate (p + 0.5) / dims, the texel centres.
//  * A volume larger than GL_MAX_3D_TEXTURE_SIZE on an axis is resampled to about half the
//    voxels on that axis, until it fits, with a message; the box in mm stays the same.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "gl_context.h"
#include "macro_cells.h"
#include "transfer_function.h"
#include "volume.h"

enum class TextureFormat {
    automatic,   // the voxel type's own: R8 for 8-bit, R16 for 16-bit, R32F for float voxels
    r32f,        // always float (exact for every voxel type; on llvmpipe R8 filters with 8-bit weights)
};

struct VolumeTexture {
    GLuint texture = 0;
    glm::ivec3 dims{0};           // texels along x, y, z (the volume's voxels unless downsampled)
    MacroCells cells;             // per cell of kCellVoxels^3 voxels its value range (common/macro_cells.h)
    glm::dvec3 spacing_mm{1.0};   // distance between texel centres, mm
    const char* format_name = ""; // "GL_R16", ...
    float value_scale = 1.0f;     // value = texture value * value_scale + value_offset
    float value_offset = 0.0f;    //   (in the volume's units, e.g. HU)
};

// GL_MAX_3D_TEXTURE_SIZE, or VR_MAX_3D_TEXTURE_SIZE when that is set and smaller (for tests).
int max_3d_texture_size();

// The volume resampled (trilinearly, common/sampler.h) to at most `max_side` voxels an axis,
// halving the intervals of each axis that is too long until it fits; same box, float voxels.
Volume downsample_to_fit(const Volume& volume, int max_side);

// The side of the shader's macro cells, voxels: chapter 06's cells, but twice as wide as its 4.  On
// llvmpipe each cell the walk visits costs more than on a CPU, and 8 was faster than 4 and than 16
// over the benchmark's views and steps (docs/07, "Skipping empty space").
constexpr int kCellVoxels = 8;

// Uploads the volume (downsampled first if it is over the limit, with a message on stdout).
VolumeTexture upload_volume_texture(const Volume& volume, TextureFormat format);

// The macro-cell texture the shader skips empty space by (chapter 06's cells, common/macro_cells.h;
// GL_R32F, one texel a cell, read with texelFetch):
//  * composite: 1 where the table is non-zero anywhere over the cell's value range, else 0 (a
//    sample in an invisible cell looks up exactly (0, 0, 0, 0): skipping it changes nothing);
//  * MIP (`table` null): the cell's largest value; a cell no brighter than the ray's maximum so
//    far, or than the bottom of the grey window, cannot change the pixel.
// `skip` false fills it with "never skip" (1, or 3e38): the same loop, nothing skipped.
GLuint upload_cell_texture(const VolumeTexture& volume, const TransferTable* table, bool skip,
                           GLuint texture = 0);

// A 1D GL_RGBA32F texture holding the table's entries (created when `texture` is 0).
GLuint upload_transfer_texture(const TransferTable& table, GLuint texture = 0);
