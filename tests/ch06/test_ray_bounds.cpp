// Ray bounds (common/ray_bounds.h, docs/06 eq. 6): every sampled cell the walk meets on a pixel's
// ray lies within that pixel's [t_first, t_last] (widened as the chapter widens it), over
// cameras near and far, cell sizes and volumes of odd shape; the border is what step 4 says;
// the bounds are tight enough to matter; and from inside the volume there are none.
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "camera.h"
#include "macro_cells.h"
#include "ray_bounds.h"

namespace {

// Air with a few bright blobs: some cells sampled (value_max > 0), most not.
Volume blobs(glm::ivec3 dims, glm::dvec3 spacing, std::uint32_t seed) {
    Volume v = make_volume("blobs", dims, spacing, VoxelType::int16);
    std::mt19937 rng(seed);
    std::int16_t* voxels = v.voxels<std::int16_t>();
    for (std::size_t n = 0; n < v.voxel_count(); ++n) voxels[n] = -1000;
    for (int blob = 0; blob < 8; ++blob) {
        const glm::ivec3 c(int(rng() % unsigned(dims.x)), int(rng() % unsigned(dims.y)), int(rng() % unsigned(dims.z)));
        for (int dz = -2; dz <= 2; ++dz)
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx) {
                    const glm::ivec3 q = glm::clamp(c + glm::ivec3(dx, dy, dz), glm::ivec3(0), dims - 1);
                    voxels[v.index(q.x, q.y, q.z)] = 1000;
                }
    }
    v.update_value_range();
    return v;
}

std::vector<std::uint8_t> sampled_where_bright(const MacroCells& cells) {
    std::vector<std::uint8_t> sampled(cells.count());
    for (std::size_t c = 0; c < cells.count(); ++c) sampled[c] = cells.value_max[c] > 0.0f;
    return sampled;
}

struct Check {
    long cells_met = 0;        // (pixel, sampled cell) pairs the walk met
    long outside = 0;          // of those, outside the pixel's bounds: must stay 0
    long rays_meeting = 0;     // rays that meet a sampled cell
    long rays_missing = 0;     // rays in the volume that meet none
    long missing_marked = 0;   // of those, marked misses() by the bounds
    std::vector<float> slack_mm;   // first sampled cell's entry minus t_first, per ray meeting one
};

// Walks every pixel's ray through all its cells (no skipping) and compares with the bounds, each
// narrowed by shrink_mm (0: as the chapter uses them).
Check check_bounds(const Volume& v, const MacroCells& cells, const std::vector<std::uint8_t>& sampled,
                   const Camera& camera, int threads, float shrink_mm = 0.0f) {
    RayBounds bounds;
    draw_ray_bounds(camera, v, cells, border_cells(cells, sampled), threads, bounds);
    Check check;
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) {
            const VoxelRay ray = voxel_ray(v, camera.ray_through_pixel(x, y));
            if (!ray.hit || ray.length_mm <= 0.0f) continue;
            WalkRange range = bounds.walk_range(x, y, ray.t_near_mm);
            range.t_begin += shrink_mm;
            range.t_end -= shrink_mm;
            float first_entry = INFINITY;
            CellWalk(cells, ray).walk(0.0f, [&](glm::ivec3, std::size_t cell, float t0, float t1) {
                if (!sampled[cell] || !(t1 > t0)) return true;   // a cell touched at a point takes no sample
                ++check.cells_met;
                first_entry = std::min(first_entry, t0);
                if (t0 < range.t_begin || t1 > range.t_end) {
                    if (++check.outside <= 3 && shrink_mm == 0.0f)
                        ADD_FAILURE() << "pixel " << x << "," << y << ": cell met at [" << t0 << ", " << t1
                                      << "], bounds [" << range.t_begin << ", " << range.t_end << "]";
                }
                return true;
            });
            if (first_entry < INFINITY) {
                ++check.rays_meeting;
                check.outside += bounds.misses(x, y);
                check.slack_mm.push_back(first_entry + ray.t_near_mm - bounds.first(x, y));
            } else {
                ++check.rays_missing;
                check.missing_marked += bounds.misses(x, y);
            }
        }
    return check;
}

}  // namespace

TEST(RayBounds, EverySampledCellOnARayLiesWithinItsPixelsBounds) {
    struct Case { glm::ivec3 dims; glm::dvec3 spacing; int cell; double azimuth, elevation, distance, fov; };
    const Case cases[] = {
        {{41, 37, 23}, {1.0, 1.0, 1.0}, 4, 0.0, 0.0, 1.0, 30.0},
        {{41, 37, 23}, {0.9, 0.9, 1.6}, 4, 37.0, 21.0, 1.0, 30.0},      // anisotropic
        {{33, 50, 17}, {0.9, 0.9, 1.6}, 3, -120.0, -50.0, 1.3, 25.0},   // odd sizes, a cell not dividing them
        {{41, 37, 23}, {1.0, 1.0, 1.0}, 8, 90.0, 0.0, 1.0, 30.0},       // axis-aligned: rays along cell faces
        {{41, 37, 23}, {1.0, 1.0, 1.0}, 4, 45.0, 35.26, 1.0, 30.0},     // along the cube diagonal: edges, corners
        {{41, 37, 23}, {1.0, 1.0, 1.0}, 4, 160.0, 70.0, 0.55, 100.0},   // close: cells behind the eye's plane
        {{41, 37, 23}, {1.0, 1.0, 1.0}, 4, 10.0, 5.0, 0.15, 120.0},     // from inside the volume
    };
    long met = 0;
    for (const Case& c : cases) {
        const Volume v = blobs(c.dims, c.spacing, 7u);
        const MacroCells cells(v, c.cell);
        const Camera camera = orbit_camera(v.bounds_min_mm(), v.bounds_max_mm(), c.azimuth, c.elevation, c.fov, 61, 47,
                                           c.distance);
        for (int threads : {1, 3}) {
            const Check check = check_bounds(v, cells, sampled_where_bright(cells), camera, threads);
            EXPECT_EQ(check.outside, 0) << "azimuth " << c.azimuth << " distance " << c.distance;
            met += check.cells_met;
        }
    }
    EXPECT_GT(met, 20000) << "the cases must meet many sampled cells to prove anything";
}

// The check can fail: with every bound narrowed by a millimetre (a quarter of a cell), the walk
// meets sampled cells outside them on many rays.
TEST(RayBounds, TheCheckCatchesBoundsThatAreTooTight) {
    const Volume v = blobs({41, 37, 23}, {1.0, 1.0, 1.0}, 7u);
    const MacroCells cells(v, 4);
    const Camera camera = orbit_camera(v.bounds_min_mm(), v.bounds_max_mm(), 37.0, 21.0, 30.0, 61, 47);
    const std::vector<std::uint8_t> sampled = sampled_where_bright(cells);
    EXPECT_EQ(check_bounds(v, cells, sampled, camera, 1).outside, 0);
    EXPECT_GT(check_bounds(v, cells, sampled, camera, 1, 1.0f).outside, 10);
}

TEST(RayBounds, TheyAreTightEnoughToMatter) {
    // Most rays that meet no sampled cell are marked as misses, and where a ray meets one, t_first
    // is typically within a cell of where it does (measured: median 2.6 mm, cells of 4 mm).
    const Volume v = blobs({48, 48, 32}, {1.0, 1.0, 1.0}, 11u);
    const MacroCells cells(v, 4);
    const Camera camera = orbit_camera(v.bounds_min_mm(), v.bounds_max_mm(), 30.0, 20.0, 30.0, 128, 128);
    Check check = check_bounds(v, cells, sampled_where_bright(cells), camera, 2);
    ASSERT_GT(check.rays_missing, 200);
    ASSERT_GT(check.rays_meeting, 200);
    EXPECT_GT(double(check.missing_marked), 0.8 * double(check.rays_missing));   // measured 0.85: the rectangles
                                                                                  // are larger than the boxes
    std::sort(check.slack_mm.begin(), check.slack_mm.end());
    const float median = check.slack_mm[check.slack_mm.size() / 2];
    EXPECT_GE(check.slack_mm.front(), -0.01f);
    EXPECT_LT(median, 4.0f * 1.7321f) << "a cell's diagonal";
}

TEST(RayBounds, TheBorderIsTheSampledCellsWithAFaceOnOneThatIsNot) {
    // A 3 x 3 x 3 block of sampled cells inside a 7 x 7 x 7 grid: all but its centre are border;
    // a sampled cell on the grid's face is border whatever its neighbours.
    const Volume v = blobs({29, 29, 29}, {1.0, 1.0, 1.0}, 1u);   // 7 x 7 x 7 cells of 4
    const MacroCells cells(v, 4);
    ASSERT_EQ(cells.dims, glm::ivec3(8, 8, 8));   // (29 - 1) / 4 + 1: the last holds the far face
    std::vector<std::uint8_t> sampled(cells.count(), 0);
    for (int z = 2; z <= 4; ++z)
        for (int y = 2; y <= 4; ++y)
            for (int x = 2; x <= 4; ++x) sampled[cells.index({x, y, z})] = 1;
    std::vector<glm::ivec3> border = border_cells(cells, sampled);
    EXPECT_EQ(border.size(), 26u);
    EXPECT_EQ(std::count(border.begin(), border.end(), glm::ivec3(3, 3, 3)), 0);
    sampled[cells.index({0, 5, 5})] = 1;
    sampled[cells.index({1, 5, 5})] = 1;   // face to face with the one on the grid's face: both border
    border = border_cells(cells, sampled);
    EXPECT_EQ(border.size(), 28u);
}

TEST(RayBounds, FromInsideTheVolumeThereAreNone) {
    const Volume v = blobs({41, 37, 23}, {1.0, 1.0, 1.0}, 7u);
    const MacroCells cells(v, 4);
    const Camera camera = orbit_camera(v.bounds_min_mm(), v.bounds_max_mm(), 10.0, 5.0, 120.0, 16, 16, 0.15);
    RayBounds bounds;
    draw_ray_bounds(camera, v, cells, border_cells(cells, sampled_where_bright(cells)), 2, bounds);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            EXPECT_EQ(bounds.first(x, y), 0.0f);
            EXPECT_EQ(bounds.last(x, y), INFINITY);
        }
}
