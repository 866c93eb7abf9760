// Where each pixel's ray can meet a cell it samples (docs/06_making_it_fast.md, "Where each ray
// starts and stops: ray bounds", eq. 6).
//
// Leaping (common/macro_cells.h) crosses large empty boxes, but a ray still walks, cell by cell,
// the empty cells just in front of the surface it is heading for, and restarts its walk after each
// leap; a ray that misses everything still crosses the whole volume.  The cells to sample can tell
// each pixel beforehand where to look, as GPU ray casters do by drawing the boxes of the bricks
// that are not empty into a depth buffer:
//  1. A ray meets a cell's box no nearer to the eye than the box's nearest point, and leaves it no
//     farther than the box's farthest corner.
//  2. With all eight corners in front of the eye, the box appears inside the rectangle around the
//     corners' images (its image is their convex hull), so only rays through pixels in that
//     rectangle (widened by a pixel against rounding) can meet it.
//  3. Per pixel, t_first is the nearest distance of step 1 over the cells whose rectangle holds the
//     pixel, t_last the farthest.  Along the ray, every point nearer than t_first and farther than
//     t_last lies in a cell that is skipped, so the walk can start at t_first and stop at t_last:
//     the samples left out are ones it would have skipped, and the image stays the same.  A pixel
//     in no rectangle has nothing to sample.
//  4. Only the border of the sampled region need be drawn: the cells on the volume's faces and
//     those with a face on a cell not sampled.  Where a ray first meets a sampled cell, at a point
//     P, it comes from a cell not sampled (or from outside the volume) that also holds P; of the
//     (at most 2 x 2 x 2) cells holding P, some sampled one shares a face with one not sampled (or
//     lies on the volume's face), so a border cell holds P and its drawing bounds the ray.  The
//     same holds where the ray last leaves a sampled cell.
// Drawing is per frame (it depends on the camera), step 4 once per table.  min and max do not
// depend on the order the cells are drawn in, so the bounds are the same for any thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "camera.h"
#include "macro_cells.h"
#include "parallel_rows.h"
#include "volume.h"

// Step 4: the sampled cells on the border of the sampled region (their coordinates).
inline std::vector<glm::ivec3> border_cells(const MacroCells& cells, const std::vector<std::uint8_t>& sampled) {
    const glm::ivec3 n = cells.dims;
    std::vector<glm::ivec3> border;
    for (int z = 0; z < n.z; ++z)
        for (int y = 0; y < n.y; ++y)
            for (int x = 0; x < n.x; ++x) {
                const glm::ivec3 c(x, y, z);
                if (!sampled[cells.index(c)]) continue;
                bool on_border = glm::any(glm::equal(c, glm::ivec3(0))) || glm::any(glm::equal(c, n - 1));
                for (int axis = 0; axis < 3 && !on_border; ++axis)
                    for (int side : {-1, 1}) {
                        glm::ivec3 neighbour = c;
                        neighbour[axis] += side;
                        on_border = on_border || !sampled[cells.index(neighbour)];
                    }
                if (on_border) border.push_back(c);
            }
    return border;
}

// The part of a ray to walk, in march()'s t (mm from where the ray enters the volume).
struct WalkRange {
    float t_begin = 0.0f;
    float t_end = INFINITY;

    // The samples to step through instead, by number (march()'s sample k sits at t = (k + 1/2) step):
    // from the first at or after t_begin, or one before it, to one past the last before t_end, or
    // one more.  The extra sample at each end is a skipped one (it adds nothing) kept against rounding.
    struct Samples { int k_begin, k_end; };
    Samples samples(float step_mm, int count) const {
        const int k_begin = std::max(0, int(std::max(t_begin, 0.0f) / step_mm - 0.5f));
        const int k_end = std::isfinite(t_end) ? std::min(count, int(std::max(t_end, 0.0f) / step_mm + 1.5f)) : count;
        return {k_begin, k_end};
    }
};

struct RayBounds {
    int width = 0;
    std::vector<float> t_first_mm;   // per pixel, from the eye: no sampled cell nearer (+inf: none at all)
    std::vector<float> t_last_mm;    // no sampled cell farther (-inf: none)
    float margin_mm = 0.0f;          // against rounding: a hundredth of the largest voxel side

    float first(int x, int y) const { return t_first_mm[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    float last(int x, int y) const { return t_last_mm[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    // Does pixel (x, y)'s ray meet no sampled cell at all?
    bool misses(int x, int y) const { return first(x, y) == INFINITY; }

    // Pixel (x, y)'s bounds as the walk's t, for its ray entering the volume at t_near_mm from the
    // eye, widened against rounding by margin_mm and 1e-5 of the distance (positions are exact to
    // about 1e-4 voxel, distances to a few float ulps).
    WalkRange walk_range(int x, int y, float t_near_mm) const {
        const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
        return {t_first_mm[i] * (1.0f - 1e-5f) - margin_mm - t_near_mm,
                t_last_mm[i] * (1.0f + 1e-5f) + margin_mm - t_near_mm};
    }
};

// Steps 1-3 for one camera, drawing the `border` cells (from border_cells).  With the eye inside
// the volume's box the argument of step 4 fails (a ray may start inside a sampled region), and
// every pixel gets [0, +inf): no bounds.
inline void draw_ray_bounds(const Camera& camera, const Volume& volume, const MacroCells& cells,
                            const std::vector<glm::ivec3>& border, int threads, RayBounds& bounds) {
    const int width = camera.width, height = camera.height;
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    bounds.width = width;
    bounds.margin_mm = 0.01f * float(std::max({volume.spacing_mm.x, volume.spacing_mm.y, volume.spacing_mm.z}));
    const glm::dvec3 volume_max_mm = volume.bounds_max_mm();
    if (glm::all(glm::greaterThanEqual(camera.eye_mm, volume.bounds_min_mm())) &&
        glm::all(glm::lessThanEqual(camera.eye_mm, volume_max_mm))) {
        bounds.t_first_mm.assign(pixels, 0.0f);
        bounds.t_last_mm.assign(pixels, INFINITY);
        return;
    }
    bounds.t_first_mm.resize(pixels);   // cleared band by band in step 3, by the thread that draws it
    bounds.t_last_mm.resize(pixels);

    // Steps 1 and 2 per cell: its rectangle of pixels and its range of distances.  A point q (from
    // the eye) appears at x = a_x (q.right) / (q.forward) + b_x, and likewise y (Camera::pixel_of,
    // Camera::image_scale); the three dot products are linear in q, so each corner's are the lower
    // corner's plus the cell's edges along the axes it adds, turned into view coordinates once.
    struct Footprint { int x0, x1, y0, y1; float t_nearest_mm, t_farthest_mm; };
    std::vector<Footprint> footprints(border.size());
    const Camera::ImageScale scale = camera.image_scale();
    const double a_x = scale.a_x, b_x = scale.b_x, a_y = scale.a_y, b_y = scale.b_y;
    const glm::dmat3 view_from_world = glm::transpose(glm::dmat3(camera.right, camera.up, camera.forward));
    const glm::dvec3 cell_mm = double(cells.cell_voxels) * volume.spacing_mm;
    const glm::dmat3 view_edges = view_from_world * glm::dmat3(cell_mm.x, 0, 0, 0, cell_mm.y, 0, 0, 0, cell_mm.z);
    // floor(x) for the rectangle's bounds, clamped to [-2, n + 2] first: no call to floor, and
    // no overflow however far off the image a corner lands.
    auto pixel_floor = [](double x, int n) { return int(std::clamp(x, -2.0, n + 2.0) + 3.0) - 3; };
    const int chunk = 1024;   // cells per task
    parallel_rows(int((border.size() + chunk - 1) / chunk), threads, [&](int task) {
        const std::size_t end = std::min(border.size(), std::size_t(task + 1) * chunk);
        for (std::size_t i = std::size_t(task) * chunk; i < end; ++i) {
            const glm::ivec3 c = border[i];
            // The cell's box in mm: voxels B c .. B (c + 1), the last ones cut at the volume's face.
            const glm::dvec3 lo = glm::dvec3(c) * cell_mm;
            const glm::dvec3 hi = glm::min(lo + cell_mm, volume_max_mm);
            const glm::dvec3 far_corner = glm::mix(hi, lo, glm::greaterThan(camera.eye_mm, 0.5 * (lo + hi)));
            Footprint f{0, width - 1, 0, height - 1, float(glm::length(glm::clamp(camera.eye_mm, lo, hi) - camera.eye_mm)),
                        float(glm::length(far_corner - camera.eye_mm))};
            const glm::dvec3 view_lo = view_from_world * (lo - camera.eye_mm);   // (q.right, q.up, q.forward)
            const glm::dvec3 part = (hi - lo) / cell_mm;                         // 1, or less for the last cells
            const glm::dvec3 edge_x = part.x * view_edges[0], edge_y = part.y * view_edges[1], edge_z = part.z * view_edges[2];
            double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, z_min = INFINITY;
            for (int corner = 0; corner < 8; ++corner) {
                const glm::dvec3 q = view_lo + (corner & 1 ? edge_x : glm::dvec3(0.0)) +
                                     (corner & 2 ? edge_y : glm::dvec3(0.0)) + (corner & 4 ? edge_z : glm::dvec3(0.0));
                z_min = std::min(z_min, q.z);
                const double per_z = 1.0 / q.z;
                const double x = a_x * q.x * per_z + b_x, y = a_y * q.y * per_z + b_y;
                x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
            }
            if (z_min > 0.0) {   // all in front (a pixel of margin each side); else the whole image, to be safe
                f.x0 = std::max(pixel_floor(x0, width) - 1, 0), f.x1 = std::min(pixel_floor(x1, width) + 1, width - 1);
                f.y0 = std::max(pixel_floor(y0, height) - 1, 0), f.y1 = std::min(pixel_floor(y1, height) + 1, height - 1);
            }
            footprints[i] = f;
        }
    });

    // Step 3, in bands of rows, each band cleared (no cell yet) and drawn by one thread: four per
    // thread, for balance.  Clearing here rather than before step 1 leaves the band in the thread's
    // cache for the drawing (with the one loop below: 0.88 of this function's time on 2 threads).
    const int band = std::max(1, (height + 4 * threads - 1) / (4 * threads));   // rows per task
    parallel_rows((height + band - 1) / band, threads, [&](int task) {
        const int band_y0 = task * band, band_y1 = std::min(band_y0 + band, height) - 1;
        const auto band_begin = std::ptrdiff_t(band_y0) * width, band_end = std::ptrdiff_t(band_y1 + 1) * width;
        std::fill(bounds.t_first_mm.begin() + band_begin, bounds.t_first_mm.begin() + band_end, INFINITY);
        std::fill(bounds.t_last_mm.begin() + band_begin, bounds.t_last_mm.begin() + band_end, -INFINITY);
        for (const Footprint& f : footprints) {
            if (f.x0 > f.x1 || f.y1 < band_y0 || f.y0 > band_y1) continue;
            for (int y = std::max(f.y0, band_y0); y <= std::min(f.y1, band_y1); ++y) {
                float* first = &bounds.t_first_mm[std::size_t(y) * std::size_t(width)];
                float* last = &bounds.t_last_mm[std::size_t(y) * std::size_t(width)];
                for (int x = f.x0; x <= f.x1; ++x) {
                    first[x] = std::min(first[x], f.t_nearest_mm);
                    last[x] = std::max(last[x], f.t_farthest_mm);
                }
            }
        }
    });
}
