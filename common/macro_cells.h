// Empty-space skipping with a grid of macro cells (docs/06_making_it_fast.md, "Macro cells"
// and "The walk").
//
// 1. The volume is cut into cells of B^3 voxels.  In voxel coordinates cell c spans [B c, B (c+1))
//    on each axis.  Each cell stores the smallest and largest voxel value over voxels B c - 1 ...
//    B (c + 1) + 1: the voxels its own samples read (trilinear reads floor(p) and floor(p) + 1:
//    the +1 border) and one voxel more on each side, so that a sample the walk below attributes
//    to the cell by its t, which rounding may put a hair outside (about 1e-4 voxel), is still
//    covered.  Every value such a sample can take, nearest or trilinear, lies in [min, max].
// 2. For compositing, a cell is visible when the transfer-function table has a non-zero entry
//    anywhere over [min, max] (a prefix count over the table: O(1) per cell).  An invisible
//    cell's samples would all look up exactly (0, 0, 0, 0) and change nothing, so skipping them
//    leaves the image bit for bit as it was.
// 3. A 3D DDA (Amanatides and Woo 1987) walks the cells a ray crosses, in order, with each cell's
//    interval [t_enter, t_exit] in mm from the ray's entry point, the t of march().  The ray keeps
//    chapter 04's samples; skipping a cell leaves out the samples whose t falls in its interval,
//    it never moves one.
// 4. Leaping: from a cell far from any visible one the walk jumps across the whole empty box
//    around it (step 4 below).
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "ray_march.h"
#include "transfer_function.h"
#include "volume.h"

struct MacroCells {
    int cell_voxels = 4;              // B: voxels along each side of a cell
    glm::ivec3 dims{0};               // cells along x, y, z: (voxel dims - 1) / B + 1
    std::vector<float> value_min;     // per cell, over the voxels its samples can read (step 1)
    std::vector<float> value_max;

    MacroCells() = default;
    MacroCells(const Volume& volume, int cell_side_voxels = 4)
        : cell_voxels(std::max(cell_side_voxels, 1)), dims((volume.dims - 1) / cell_voxels + 1) {
        const std::size_t count = std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z);
        value_min.assign(count, 0.0f);
        value_max.assign(count, 0.0f);
        visit_voxels(volume, [&](const auto* voxels) {
            for (int cz = 0; cz < dims.z; ++cz)
                for (int cy = 0; cy < dims.y; ++cy)
                    for (int cx = 0; cx < dims.x; ++cx) {
                        const glm::ivec3 c(cx, cy, cz);
                        const glm::ivec3 lo = glm::max(c * cell_voxels - 1, glm::ivec3(0));
                        const glm::ivec3 hi = glm::min((c + 1) * cell_voxels + 1, volume.dims - 1);
                        float v_min = INFINITY, v_max = -INFINITY;
                        for (int k = lo.z; k <= hi.z; ++k)
                            for (int j = lo.y; j <= hi.y; ++j)
                                for (int i = lo.x; i <= hi.x; ++i) {
                                    const float v = float(voxels[volume.index(i, j, k)]);
                                    v_min = std::min(v_min, v);
                                    v_max = std::max(v_max, v);
                                }
                        value_min[index(c)] = v_min;
                        value_max[index(c)] = v_max;
                    }
        });
    }

    std::size_t index(glm::ivec3 c) const {
        return std::size_t(c.x) + std::size_t(dims.x) * (std::size_t(c.y) + std::size_t(dims.y) * std::size_t(c.z));
    }
    std::size_t count() const { return value_min.size(); }
};

// Step 2: which cells a composite ray must sample, for one transfer-function table.  The table's
// lookup reads entries int(u) and int(u) + 1 for u = (v - lo) (N - 1) / (hi - lo); over [min, max]
// that is entries int(u(min)) ... int(u(max)) + 1, widened by one more on each side against a
// trilinear value rounding an ulp past its corners.
inline std::vector<std::uint8_t> visible_cells(const MacroCells& cells, const TransferTable& table) {
    const int n = int(table.rgba.size());
    std::vector<int> nonzero_before(std::size_t(n) + 1, 0);   // prefix count of non-zero entries
    for (int i = 0; i < n; ++i)
        nonzero_before[std::size_t(i) + 1] =
            nonzero_before[std::size_t(i)] + (table.rgba[std::size_t(i)] != glm::vec4(0.0f));
    const float index_scale = float(n - 1) / (table.value_hi - table.value_lo);   // as lookup()
    auto entry = [&](float value) {
        const float u = std::clamp((value - table.value_lo) * index_scale, 0.0f, float(n - 1));
        return int(u);
    };
    std::vector<std::uint8_t> visible(cells.count());
    for (std::size_t c = 0; c < cells.count(); ++c) {
        // [exercise:visible_cells] is any entry the cell's samples can read non-zero? (docs/06, eq. 1)
        const int first = std::max(entry(cells.value_min[c]) - 1, 0);
        const int last = std::min(entry(cells.value_max[c]) + 2, n - 1);
        visible[c] = nonzero_before[std::size_t(last) + 1] - nonzero_before[std::size_t(first)] > 0;
        // [/exercise:visible_cells] stub: visible[c] = 1;
    }
    return visible;
}

// An upper bound of any trilinear value computed in float from corners at most `v`: the lerps
// can round a few ulps past their largest corner (16 ulps of margin).
inline float rounded_up(float v) { return v + std::fabs(v) * 1e-6f + 1e-30f; }

// For MIP, the cells that can rise above the grey window's black `window_lo` (docs/06, eq. 2):
// only those can be sampled.
inline std::vector<std::uint8_t> brighter_cells(const MacroCells& cells, float window_lo) {
    std::vector<std::uint8_t> brighter(cells.count());
    for (std::size_t c = 0; c < cells.count(); ++c) brighter[c] = rounded_up(cells.value_max[c]) > window_lo;
    return brighter;
}

// floor(x) clamped to [0, hi], without a call to floor (SSE2 has no rounding instruction): for
// 0 < x < hi, int() truncation is floor(); x <= 0 (and NaN) gives 0, x >= hi gives hi.
inline int floor_clamped(float x, int hi) { return x >= float(hi) ? hi : (x > 0.0f ? int(x) : 0); }

// ceil(x) clamped to [0, hi] in the same way: for 0 < x < hi, int(x), plus 1 unless x is whole.
inline int ceil_clamped(float x, int hi) {
    if (!(x > 0.0f)) return 0;
    if (x >= float(hi)) return hi;
    const int i = int(x);
    return i + (float(i) < x);
}

// Step 3, the DDA, set up once per ray (the reciprocals, so that restarting after a leap costs
// no division): walk(t_start, visit) calls visit(cell, index, t_enter_mm, t_exit_mm) for each
// cell the ray crosses from t = t_start on (its coordinates and its index in value_min /
// value_max), front to back, the intervals joining without gaps up to t_stop (the ray's end, or
// sooner: common/ray_bounds.h).  visit returns false to stop.
struct CellWalk {
    const MacroCells& cells;
    const VoxelRay& ray;
    float side, per_side;          // B and 1 / B, voxels
    glm::vec3 per_direction;       // 1 / direction_voxel per axis (infinite where it is 0)
    glm::ivec3 step;               // +1, -1 or 0 per axis
    glm::vec3 t_delta;             // t across one cell per axis
    float t_stop;                  // where the walk ends, <= ray.length_mm

    CellWalk(const MacroCells& grid, const VoxelRay& r, float t_stop_mm = INFINITY)
        : cells(grid), ray(r), side(float(grid.cell_voxels)), per_side(1.0f / float(grid.cell_voxels)),
          t_stop(std::min(t_stop_mm, r.length_mm)) {
        for (int axis = 0; axis < 3; ++axis) {
            const float d = ray.direction_voxel[axis];
            per_direction[axis] = d != 0.0f ? 1.0f / d : INFINITY;   // parallel: no face is ever crossed
            step[axis] = d > 0.0f ? 1 : (d < 0.0f ? -1 : 0);
            t_delta[axis] = d != 0.0f ? side * std::fabs(per_direction[axis]) : INFINITY;
        }
    }

    template <class Visit>
    void walk(float t_start, Visit&& visit) const {
        glm::ivec3 c;
        glm::vec3 t_next;   // t of the next cell face per axis
        for (int axis = 0; axis < 3; ++axis) {
            const float p = ray.entry_voxel[axis], d = ray.direction_voxel[axis];
            c[axis] = floor_clamped((p + t_start * d) * per_side, cells.dims[axis] - 1);
            t_next[axis] = step[axis] == 0 ? INFINITY
                                           : (float(c[axis] + (step[axis] > 0)) * side - p) * per_direction[axis];
        }
        float t_enter = t_start;
        for (;;) {
            const int axis = t_next.x <= t_next.y ? (t_next.x <= t_next.z ? 0 : 2)
                                                  : (t_next.y <= t_next.z ? 1 : 2);
            const float t_exit = std::min(std::max(t_next[axis], t_enter), t_stop);
            if (!visit(c, cells.index(c), t_enter, t_exit)) return;
            if (t_exit >= t_stop) return;
            c[axis] += step[axis];
            t_next[axis] += t_delta[axis];
            if (c[axis] < 0 || c[axis] >= cells.dims[axis]) {   // rounding: out before t = length
                c[axis] = std::clamp(c[axis], 0, cells.dims[axis] - 1);   // stay in the last cell
                t_next[axis] = INFINITY;                                  // up to the end
            }
            t_enter = t_exit;
        }
    }
};

// Step 4, leaping (the "proximity clouds" of Cohen and Sheffer 1994): per cell, the Chebyshev
// distance in cells to the nearest cell that must be sampled (0 for those), at most 255.  Every
// cell within d - 1 of a cell at distance d may be skipped, so a ray in it can leap straight to
// where it leaves the box of (2d - 1)^3 cells around it.  A sample the leap leaves out lies in
// the box to rounding, so in the footprint (step 1) of one of its cells.  Two raster passes over the 26
// neighbours compute the distance exactly (Rosenfeld and Pfaltz's chessboard transform).
inline std::vector<std::uint8_t> empty_distance(const MacroCells& cells, const std::vector<std::uint8_t>& sampled) {
    const glm::ivec3 n = cells.dims;
    std::vector<std::uint8_t> distance(cells.count());
    for (std::size_t i = 0; i < distance.size(); ++i) distance[i] = sampled[i] ? 0 : 255;
    auto relax = [&](int x, int y, int z, int direction) {   // from the neighbours already passed
        // [exercise:chessboard_distance] the smallest of the cell's and its passed neighbours' + 1
        int best = distance[cells.index({x, y, z})];
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int order = direction * (dz != 0 ? dz : dy != 0 ? dy : dx);   // < 0: passed
                    const glm::ivec3 q(x + dx, y + dy, z + dz);
                    if (order >= 0 || glm::any(glm::lessThan(q, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(q, n)))
                        continue;
                    best = std::min(best, distance[cells.index(q)] + 1);
                }
        distance[cells.index({x, y, z})] = std::uint8_t(best);
        // [/exercise:chessboard_distance] stub: (void)x; (void)y; (void)z; (void)direction;
    };
    for (int z = 0; z < n.z; ++z)
        for (int y = 0; y < n.y; ++y)
            for (int x = 0; x < n.x; ++x) relax(x, y, z, 1);
    for (int z = n.z - 1; z >= 0; --z)
        for (int y = n.y - 1; y >= 0; --y)
            for (int x = n.x - 1; x >= 0; --x) relax(x, y, z, -1);
    return distance;
}

// The samples of march() (common/ray_march.h) by number, at exactly its positions: k = 0 .. n - 1
// at entry + (k + 1/2) step_voxel, then the residual step's (k = n) at t = n step + residual / 2.
struct MarchSamples {
    const VoxelRay& ray;
    float step_mm;                     // the full step
    RaySteps steps;                    // n full steps and the residual
    glm::vec3 step_voxel;              // one full step, voxels
    float t_residual;                  // the residual step's midpoint
    int count;                         // n, plus 1 with a residual step

    MarchSamples(const VoxelRay& r, float step)
        : ray(r), step_mm(step), steps(ray_steps(r.length_mm, step)), step_voxel(step * r.direction_voxel),
          t_residual(float(steps.full_steps) * step + 0.5f * steps.residual_mm),
          count(steps.full_steps + (steps.residual_mm > 0.0f ? 1 : 0)) {}

    glm::vec3 position(int k) const {
        return k < steps.full_steps ? ray.entry_voxel + (float(k) + 0.5f) * step_voxel
                                    : ray.entry_voxel + t_residual * ray.direction_voxel;
    }
    float length_mm(int k) const { return k < steps.full_steps ? step_mm : steps.residual_mm; }
};

// A leap costs several steps of the walk (a fresh start of the DDA, the box's faces), so the walk
// leaps only from cells at least this far from the nearest one to sample: the box is then 7^3
// cells or more, and the ray crosses at least 3 of them (docs/06, "Leaping").
constexpr int kLeapDistance = 4;

// march() with skipping.  For each cell of the walk, skip_cell(cell index) says whether its
// samples may be left out; take(k_begin, k_end) takes samples k_begin .. k_end - 1 in order and
// returns false to stop the ray (early termination).  With `distance` (step 4, made from cells
// that skip_cell always skips) the walk also leaps across empty boxes.  The walk covers only
// t_begin .. t_end: every cell outside must be one skip_cell skips (common/ray_bounds.h).
template <class SkipCell, class Take>
inline void march_skipping(const MacroCells& cells, const MarchSamples& samples, SkipCell&& skip_cell, Take&& take,
                           const std::vector<std::uint8_t>* distance = nullptr, float t_begin = 0.0f,
                           float t_end = INFINITY) {
    const VoxelRay& ray = samples.ray;
    const int full = samples.steps.full_steps, count = samples.count;
    const float steps_per_mm = 1.0f / samples.step_mm;
    auto count_before = [&](float t) {            // samples with t_k < t, to rounding (step 1)
        if (t >= ray.length_mm) return count;
        const int n = ceil_clamped(t * steps_per_mm - 0.5f, full);
        return n == full && count > full && samples.t_residual < t ? count : n;
    };
    const float side = float(cells.cell_voxels);
    const CellWalk walk(cells, ray, t_end);
    t_begin = std::max(t_begin, 0.0f);
    if (t_begin >= walk.t_stop) return;           // nothing to sample on this ray
    int k = count_before(t_begin);                // the next sample not yet taken or skipped
    // Skipped cells do not move k one by one: k catches up once, at the next cell taken, to the
    // last skipped cell's exit (the count is the same; a run of skipped cells costs no counting).
    float t_skipped_to = -1.0f;                   // < 0: k is up to date
    auto catch_up = [&] {
        if (t_skipped_to >= 0.0f) k = std::max(k, count_before(t_skipped_to));
        t_skipped_to = -1.0f;
    };
    bool go = true;
    float t_start = t_begin;
    // [quote:march_skipping] the walk: leap across empty boxes, skip invisible cells, take the rest
    for (bool leaped = true; leaped && go;) {
        leaped = false;
        walk.walk(t_start, [&](glm::ivec3 c, std::size_t cell, float, float t_exit) {
            if (distance && (*distance)[cell] >= kLeapDistance) {   // leap across the empty box around c
                const int r = (*distance)[cell] - 1;
                float t_leave = walk.t_stop;      // where the ray leaves the box of cells c +- r
                for (int axis = 0; axis < 3; ++axis)
                    if (walk.step[axis] != 0) {
                        const int face = walk.step[axis] > 0 ? std::min(c[axis] + r + 1, cells.dims[axis])
                                                             : std::max(c[axis] - r, 0);
                        t_leave = std::min(t_leave, (float(face) * side - ray.entry_voxel[axis]) * walk.per_direction[axis]);
                    }
                if (t_leave > t_exit) {
                    k = std::max(k, count_before(t_leave));
                    t_skipped_to = -1.0f;         // k is past every cell skipped before
                    t_start = t_leave;
                    leaped = t_leave < walk.t_stop;
                    return false;                 // restart the walk where the ray leaves the box
                }
            }
            if (skip_cell(cell)) {                // its samples are left out
                t_skipped_to = t_exit;
                return true;
            }
            catch_up();
            const int end = std::max(k, count_before(t_exit));
            if (end > k) go = take(k, end);
            k = end;
            return go;
        });
    }
    catch_up();
    if (go && k < count && walk.t_stop >= ray.length_mm) take(k, count);   // rounding: any left at the end
    // [/quote:march_skipping]
}
