// Four samples of one ray at once, one per lane of SSE2's 4-float registers (docs/06_making_it_fast.md,
// "Four samples at a time").
//
// Sample by sample (eq. 7), a ray's samples k .. k + 3 do not depend on each other until they are
// composited: their positions, voxel cells, bits (eq. 5) and trilinear values can be computed side
// by side.  Each lane does exactly what VoxelGrid::cell_in_box and linear_in_cell (common/sampler.h)
// do for one sample, the same operations in the same order, so its value is the scalar code's bit
// for bit; only the compositing, which needs what lies in front, stays one sample at a time.
// The voxels are still read one by one (SSE2 has no gather): what the lanes share is the
// arithmetic around them.  Where SSE2 is missing (other processors than x86-64) `available` is
// false and chapter 06 takes one sample at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <glm/glm.hpp>

#include "cell_max.h"
#include "ray_march.h"
#include "sampler.h"
#include "transfer_function.h"

template <class T>
struct FourSamples {
#if defined(__SSE2__)
    static constexpr bool available = true;

    const VoxelGrid<T>& grid;
    __m128 entry_x, entry_y, entry_z;   // the ray's entry point, voxels, in all four lanes
    __m128 step_x, step_y, step_z;      // one full step, voxels
    __m128 last_x, last_y, last_z;      // the last cell's lower corner, as float
    __m128i stride_y, stride_z;         // the grid's strides, in all four lanes

    // a * b in each 32-bit lane, the low 32 bits (SSE2 multiplies only lanes 0 and 2 at a time).
    static __m128i times(__m128i a, __m128i b) {
        const __m128i even = _mm_mul_epu32(a, b);                                        // lanes 0, 2
        const __m128i odd = _mm_mul_epu32(_mm_srli_si128(a, 4), _mm_srli_si128(b, 4));    // lanes 1, 3
        return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)), _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
    }

    FourSamples(const VoxelGrid<T>& voxel_grid, const VoxelRay& ray, glm::vec3 step_voxel)
        : grid(voxel_grid),
          entry_x(_mm_set1_ps(ray.entry_voxel.x)), entry_y(_mm_set1_ps(ray.entry_voxel.y)), entry_z(_mm_set1_ps(ray.entry_voxel.z)),
          step_x(_mm_set1_ps(step_voxel.x)), step_y(_mm_set1_ps(step_voxel.y)), step_z(_mm_set1_ps(step_voxel.z)),
          last_x(_mm_set1_ps(float(voxel_grid.last_cell.x))), last_y(_mm_set1_ps(float(voxel_grid.last_cell.y))),
          last_z(_mm_set1_ps(float(voxel_grid.last_cell.z))),
          stride_y(_mm_set1_epi32(int(voxel_grid.stride_y))), stride_z(_mm_set1_epi32(int(voxel_grid.stride_z))) {}

    // Full steps k .. k + 3 (all before the residual step): index[l] gets sample k + l's voxel cell,
    // and bit l of the result says whether may_show(index[l]) holds (composite: the cell's bit, eq. 5;
    // MIP: its largest voxel can beat the maximum so far, eq. 8); when any bit is set, values[0..3]
    // get all four trilinear values.
    template <class MayShow>
    unsigned at(int k, MayShow&& may_show_cell, int index[4], float values[4]) const {
        // [quote:four_samples] four samples' positions, cells, bits and trilinear values, one per lane
        // Positions, as MarchSamples::position: entry + (k + 1/2) step, k + 1/2 exact in float.
        const __m128 k_half = _mm_add_ps(_mm_cvtepi32_ps(_mm_setr_epi32(k, k + 1, k + 2, k + 3)), _mm_set1_ps(0.5f));
        const __m128 p_x = _mm_add_ps(entry_x, _mm_mul_ps(k_half, step_x));
        const __m128 p_y = _mm_add_ps(entry_y, _mm_mul_ps(k_half, step_y));
        const __m128 p_z = _mm_add_ps(entry_z, _mm_mul_ps(k_half, step_z));
        // The cells, as cell_in_box: min(int(p), last) is int(min(p, last)) for p > -1.
        const __m128i i = _mm_cvttps_epi32(_mm_min_ps(p_x, last_x));
        const __m128i j = _mm_cvttps_epi32(_mm_min_ps(p_y, last_y));
        const __m128i k_cell = _mm_cvttps_epi32(_mm_min_ps(p_z, last_z));
        // Their indices i + nx (j + ny k), four at a time in 32 bits (main() checks that they fit).
        _mm_storeu_si128(reinterpret_cast<__m128i*>(index),
                         _mm_add_epi32(i, _mm_add_epi32(times(j, stride_y), times(k_cell, stride_z))));
        unsigned may_show = 0;
        for (int lane = 0; lane < 4; ++lane) may_show |= unsigned(bool(may_show_cell(index[lane]))) << lane;
        if (may_show == 0) return 0;   // none can show: no voxel read
        // The weights and the seven lerps, as linear_in_cell, four at a time.
        const __m128 f_x = _mm_sub_ps(p_x, _mm_cvtepi32_ps(i));
        const __m128 f_y = _mm_sub_ps(p_y, _mm_cvtepi32_ps(j));
        const __m128 f_z = _mm_sub_ps(p_z, _mm_cvtepi32_ps(k_cell));
        const T* v = grid.voxels;
        auto corner = [&](std::ptrdiff_t d) {   // the corner at offset d of each lane's cell
            if constexpr (std::is_integral_v<T>)   // 8- and 16-bit voxels: exact as int, then one conversion for four
                return _mm_cvtepi32_ps(_mm_setr_epi32(int(v[index[0] + d]), int(v[index[1] + d]), int(v[index[2] + d]), int(v[index[3] + d])));
            else
                return _mm_setr_ps(float(v[index[0] + d]), float(v[index[1] + d]), float(v[index[2] + d]), float(v[index[3] + d]));
        };
        auto lerp = [](__m128 a, __m128 b, __m128 f) { return _mm_add_ps(a, _mm_mul_ps(f, _mm_sub_ps(b, a))); };
        const std::ptrdiff_t dx = grid.corner_offset.x, dy = grid.corner_offset.y, dz = grid.corner_offset.z;
        // The x lerp of corners d and d + dx.  With int16 voxels (the CT) the two sit side by side
        // in memory (dx = 1): one 32-bit load per lane reads both, and shifts split it into its low
        // half (corner d, little-endian x86) and its high half, the same integers as two reads.
        auto along_x = [&](std::ptrdiff_t d) {
            if constexpr (std::is_same_v<T, std::int16_t>) {
                if (dx == 1) {
                    std::int32_t pair[4];
                    for (int lane = 0; lane < 4; ++lane) std::memcpy(&pair[lane], v + index[lane] + d, 4);
                    const __m128i both = _mm_setr_epi32(pair[0], pair[1], pair[2], pair[3]);
                    const __m128i low = _mm_srai_epi32(_mm_slli_epi32(both, 16), 16);   // sign-extended
                    const __m128i high = _mm_srai_epi32(both, 16);
                    return lerp(_mm_cvtepi32_ps(low), _mm_cvtepi32_ps(high), f_x);
                }
            }
            return lerp(corner(d), corner(d + dx), f_x);
        };
        const __m128 c00 = along_x(0);
        const __m128 c10 = along_x(dy);
        const __m128 c01 = along_x(dz);
        const __m128 c11 = along_x(dz + dy);
        _mm_storeu_ps(values, lerp(lerp(c00, c10, f_y), lerp(c01, c11, f_y), f_z));
        return may_show;
        // [/quote:four_samples]
    }

    // Chapter 04's loop body for the four lanes, in order (the "Compositing four lanes" of docs/06).
    // The lanes that chapter 04 would composite (bit set, value not transparent) are found from the
    // bits at once; only those are looked up, as TransferTable::lookup looks up one value (the same
    // operations in the same order), and composited under in_front, one after another.  The others
    // would add (0, 0, 0, 0), which changes nothing, so they are left out without a branch of their
    // own.  Stops after the lane that makes the ray opaque (returns false), or after the lane where
    // `misses`, the run of samples in a row that cannot show, reaches walk_again; k moves past each
    // lane taken, and `misses` and `read` (the samples read) follow from the bits of those lanes.
    // [quote:four_lookups] the lanes that show: their table entries and the compositing, in order
    bool composite(const TransferTable& table, const float values[4], unsigned may_show, float opaque_alpha,
                   int walk_again, glm::vec4& in_front, int& k, int& misses, int& read) const {
        unsigned taken = 0xfu;                  // the lanes taken: bit l for lane l
        if (walk_again - misses < 4) {          // the run of misses may reach walk_again in these four
            for (int lane = 0, run = misses; lane < 4; ++lane) {
                run = (may_show >> lane) & 1u ? 0 : run + 1;
                if (run >= walk_again) { taken = (2u << lane) - 1u; break; }   // up to this lane
            }
        }
        const __m128 value = _mm_loadu_ps(values);
        const unsigned not_transparent = unsigned(_mm_movemask_ps(_mm_cmpnlt_ps(value, _mm_set1_ps(table.invisible_below))));
        // u = (value - lo) (N - 1) / (hi - lo), clamped to [0, N - 1]; entry i = int(u), i + 1 (or i at the end), weight u - i.
        const __m128 u = _mm_mul_ps(_mm_sub_ps(value, _mm_set1_ps(table.value_lo)), _mm_set1_ps(table.index_scale()));
        const __m128 clamped = _mm_max_ps(_mm_min_ps(u, _mm_set1_ps(table.last_index())), _mm_setzero_ps());
        const __m128i entry = _mm_cvttps_epi32(clamped);
        alignas(16) int lane_entry[4];
        alignas(16) float lane_f[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lane_entry), entry);
        _mm_store_ps(lane_f, _mm_sub_ps(clamped, _mm_cvtepi32_ps(entry)));
        const int entries = int(table.rgba.size());
        __m128 front = _mm_loadu_ps(&in_front.x);
        auto alpha = [](__m128 c) { return _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3)); };   // (a, a, a, a)
        bool opaque = false;
        // The lanes that show, lowest first: the lowest set bit of `shows` each time, then cleared.
        for (unsigned shows = taken & may_show & not_transparent; shows != 0; shows &= shows - 1) {
            const int lane = __builtin_ctz(shows);
            const int i = lane_entry[lane], j = i + 1 < entries ? i + 1 : i;
            const __m128 e_i = _mm_loadu_ps(&table.rgba[std::size_t(i)].x), e_j = _mm_loadu_ps(&table.rgba[std::size_t(j)].x);
            const __m128 sample_rgba = _mm_add_ps(e_i, _mm_mul_ps(_mm_set1_ps(lane_f[lane]), _mm_sub_ps(e_j, e_i)));
            front = _mm_add_ps(front, _mm_mul_ps(_mm_sub_ps(_mm_set1_ps(1.0f), alpha(front)), sample_rgba));   // "under"
            if (!(_mm_cvtss_f32(alpha(front)) < opaque_alpha)) {   // early ray termination: no lane after this one
                opaque = true;
                taken = (2u << lane) - 1u;
                break;
            }
        }
        _mm_storeu_ps(&in_front.x, front);
        // The counts, as one sample at a time keeps them: every lane taken whose bit is set is read
        // and ends a run of misses; the lanes taken after the last such one continue the run.
        static constexpr int kBitsSet[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};   // of 4 bits (no popcnt in SSE2's x86-64)
        const unsigned read_lanes = may_show & taken;
        const int lanes = kBitsSet[taken];
        read += kBitsSet[read_lanes];
        misses = read_lanes == 0 ? misses + lanes : lanes - 1 - (31 - __builtin_clz(read_lanes));
        k += lanes;
        return !opaque;
    }
    // [/quote:four_lookups]
#else
    static constexpr bool available = false;
    FourSamples(const VoxelGrid<T>&, const VoxelRay&, glm::vec3) {}
    template <class MayShow>
    unsigned at(int, MayShow&&, int*, float*) const { return 0; }
    bool composite(const TransferTable&, const float*, unsigned, float, int, glm::vec4&, int&, int&, int&) const { return true; }
#endif
};
