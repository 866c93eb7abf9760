// The macro-cell grid (common/macro_cells.h): min/max over each cell's footprint, the walk's
// intervals join and every sample of chapter 04's grid lies in the footprint of the cell its t
// falls in, skipping and leaping keep every pixel bit for bit, the empty distance is exact, and a
// cell marked invisible really looks up zero everywhere in its footprint; and the per-sample voxel-cell
// bits are chapter 04's test.
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "cell_max.h"
#include "macro_cells.h"
#include "sampler.h"

namespace {

Volume random_volume(glm::ivec3 dims, glm::dvec3 spacing, std::uint32_t seed) {
    Volume v = make_volume("random", dims, spacing, VoxelType::int16);
    std::mt19937 rng(seed);
    std::int16_t* voxels = v.voxels<std::int16_t>();
    // Mostly "air" with a few dense blobs, so that some cells are visible and most are not.
    for (std::size_t n = 0; n < v.voxel_count(); ++n) voxels[n] = std::int16_t(-1000 + int(rng() % 200));
    for (int blob = 0; blob < 6; ++blob) {
        const glm::ivec3 c(int(rng() % unsigned(dims.x)), int(rng() % unsigned(dims.y)), int(rng() % unsigned(dims.z)));
        voxels[v.index(c.x, c.y, c.z)] = std::int16_t(1200);
    }
    v.update_value_range();
    return v;
}

std::vector<Ray> random_rays(const Volume& v, int count, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const glm::dvec3 centre = 0.5 * v.bounds_max_mm();
    const double radius = glm::length(v.bounds_max_mm());
    std::vector<Ray> rays;
    while (int(rays.size()) < count) {
        const glm::dvec3 eye = centre + radius * glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
        const glm::dvec3 target = centre + 0.5 * v.bounds_max_mm() * glm::dvec3(u(rng), u(rng), u(rng));
        rays.push_back({eye, glm::normalize(target - eye)});
    }
    // Axis-parallel rays (zero direction components) and one along a cell boundary plane.
    rays.push_back({centre + glm::dvec3(-radius, 0.0, 0.0), {1.0, 0.0, 0.0}});
    rays.push_back({glm::dvec3(8.0, -radius, 8.0) * v.spacing_mm, {0.0, 1.0, 0.0}});
    return rays;
}

}  // namespace

TEST(MacroCells, MinMaxCoverTheFootprintWithItsBorder) {
    const Volume v = random_volume({29, 17, 9}, {1.0, 1.0, 1.0}, 1u);
    const MacroCells cells(v, 8);
    EXPECT_EQ(cells.dims, glm::ivec3(4, 3, 2));   // (dims - 1) / 8 + 1
    for (int cz = 0; cz < cells.dims.z; ++cz)
        for (int cy = 0; cy < cells.dims.y; ++cy)
            for (int cx = 0; cx < cells.dims.x; ++cx) {
                const glm::ivec3 c(cx, cy, cz);
                const glm::ivec3 lo = glm::max(c * 8 - 1, glm::ivec3(0)), hi = glm::min(c * 8 + 9, v.dims - 1);
                float v_lo = INFINITY, v_hi = -INFINITY;
                for (int k = lo.z; k <= hi.z; ++k)
                    for (int j = lo.y; j <= hi.y; ++j)
                        for (int i = lo.x; i <= hi.x; ++i) {
                            v_lo = std::min(v_lo, v.value(i, j, k));
                            v_hi = std::max(v_hi, v.value(i, j, k));
                        }
                EXPECT_EQ(cells.value_min[cells.index(c)], v_lo);
                EXPECT_EQ(cells.value_max[cells.index(c)], v_hi);
            }
}

TEST(MacroCells, WalkJoinsAndEverySampleIsInsideItsCellsFootprint) {
    // The DDA's intervals join from 0 to the ray's length, and every sample of march() whose t
    // falls in a cell's interval reads only voxels of that cell's footprint (B c - 1 .. B (c+1) + 1).
    const Volume v = random_volume({61, 45, 23}, {0.9, 0.9, 1.6}, 2u);
    const MacroCells cells(v, 8);
    int samples_checked = 0;
    for (float step : {0.45f, 0.7f, 3.1f})
        for (const Ray& world : random_rays(v, 200, 3u)) {
            const VoxelRay ray = voxel_ray(v, world);
            if (!ray.hit) continue;
            struct Interval { glm::ivec3 cell; float t0, t1; };
            std::vector<Interval> intervals;
            CellWalk(cells, ray).walk(0.0f, [&](glm::ivec3 c, std::size_t, float t0, float t1) {
                intervals.push_back({c, t0, t1});
                return true;
            });
            ASSERT_FALSE(intervals.empty());
            EXPECT_EQ(intervals.front().t0, 0.0f);
            EXPECT_EQ(intervals.back().t1, ray.length_mm);
            for (std::size_t i = 1; i < intervals.size(); ++i) {
                EXPECT_EQ(intervals[i].t0, intervals[i - 1].t1) << "no gap, no overlap";
            }
            const MarchSamples samples(ray, step);
            std::size_t at = 0;
            for (int k = 0; k < samples.count; ++k) {
                const float t = k < samples.steps.full_steps ? (float(k) + 0.5f) * step : samples.t_residual;
                while (at + 1 < intervals.size() && intervals[at].t1 <= t) ++at;
                const glm::vec3 q = glm::clamp(samples.position(k), glm::vec3(0.0f), glm::vec3(v.dims - 1));
                for (int axis = 0; axis < 3; ++axis) {
                    EXPECT_GE(std::floor(q[axis]), float(intervals[at].cell[axis] * 8 - 1));
                    EXPECT_LE(std::floor(q[axis]) + 1.0f, float(intervals[at].cell[axis] * 8 + 9));
                }
                ++samples_checked;
            }
        }
    EXPECT_GT(samples_checked, 10000);
}

namespace {

// Front to back with early termination over march()'s samples, and the same with skipping.
glm::vec4 composite_plain(const VoxelGrid<std::int16_t>& grid, const TransferTable& table, const VoxelRay& ray,
                          float step, int& samples) {
    glm::vec4 sum(0.0f);
    march(ray, step, [&](glm::vec3 p, float length) {
        ++samples;
        sum += (1.0f - sum.a) * table.lookup_for_length(grid.linear_in_box(p), length);
        return sum.a < 0.99f;
    });
    return sum;
}

glm::vec4 composite_skipping(const VoxelGrid<std::int16_t>& grid, const TransferTable& table, const VoxelRay& ray,
                             float step, const MacroCells& cells, const std::vector<std::uint8_t>& visible,
                             const std::vector<std::uint8_t>* distance, int& samples) {
    const MarchSamples ray_samples(ray, step);
    glm::vec4 sum(0.0f);
    march_skipping(cells, ray_samples, [&](std::size_t c) { return !visible[c]; },
                   [&](int k0, int k1) {
                       for (int k = k0; k < k1; ++k) {
                           ++samples;
                           sum += (1.0f - sum.a) * table.lookup_for_length(grid.linear_in_box(ray_samples.position(k)),
                                                                           ray_samples.length_mm(k));
                           if (!(sum.a < 0.99f)) return false;
                       }
                       return true;
                   },
                   distance);
    return sum;
}

}  // namespace

TEST(MacroCells, MarchSamplesAreMarchsSamples) {
    const Volume v = random_volume({61, 45, 23}, {0.9, 0.9, 1.6}, 2u);
    for (float step : {0.45f, 3.1f})
        for (const Ray& world : random_rays(v, 50, 8u)) {
            const VoxelRay ray = voxel_ray(v, world);
            if (!ray.hit) continue;
            const MarchSamples samples(ray, step);
            int k = 0;
            march(ray, step, [&](glm::vec3 p, float length) {
                EXPECT_EQ(samples.position(k), p) << k;
                EXPECT_EQ(samples.length_mm(k), length) << k;
                ++k;
                return true;
            });
            EXPECT_EQ(k, samples.count);
        }
}

TEST(MacroCells, SkippingKeepsEveryPixelBitForBit) {
    const Volume v = random_volume({61, 45, 23}, {0.9, 0.9, 1.6}, 2u);
    const VoxelGrid<std::int16_t> grid(v, v.voxels<std::int16_t>());
    const TransferFunction tf = load_transfer_function("ct-bone");
    long long plain_samples = 0, skipping_samples = 0, leaping_samples = 0;
    for (int side : {4, 8}) {
        const MacroCells cells(v, side);
        for (float step : {0.45f, 0.9f, 3.1f}) {
            const TransferTable table(tf, step, v.value_min, v.value_max);
            const std::vector<std::uint8_t> visible = visible_cells(cells, table);
            const std::vector<std::uint8_t> distance = empty_distance(cells, visible);
            for (const Ray& world : random_rays(v, 300, 3u)) {
                const VoxelRay ray = voxel_ray(v, world);
                if (!ray.hit) continue;
                int a = 0, b = 0, c = 0;
                const glm::vec4 plain = composite_plain(grid, table, ray, step, a);
                const glm::vec4 skipping = composite_skipping(grid, table, ray, step, cells, visible, nullptr, b);
                const glm::vec4 leaping = composite_skipping(grid, table, ray, step, cells, visible, &distance, c);
                EXPECT_EQ(plain, leaping) << "leaping, cell " << side << " step " << step;
                EXPECT_LE(c, b + 2) << "leaping takes no more samples than skipping cell by cell";
                leaping_samples += c;
                EXPECT_EQ(plain, skipping) << "cell " << side << " step " << step << " ray " << world.origin.x << "," << world.origin.y << "," << world.origin.z << " dir " << world.direction.x << "," << world.direction.y << "," << world.direction.z << " samples " << a << " vs " << b;
                plain_samples += a;
                skipping_samples += b;
            }
        }
    }
    EXPECT_LT(skipping_samples, plain_samples / 2) << "most of the test volume is empty";
    EXPECT_LE(leaping_samples, skipping_samples + 1000);
}

TEST(MacroCells, SamplesAreTakenInOrderOnce) {
    // Whatever is skipped, take() sees increasing, disjoint runs of sample numbers.
    const Volume v = random_volume({61, 45, 23}, {0.9, 0.9, 1.6}, 2u);
    const MacroCells cells(v, 4);
    std::vector<std::uint8_t> every_other(cells.count());
    for (std::size_t c = 0; c < cells.count(); ++c) every_other[c] = c % 2;
    const std::vector<std::uint8_t> distance = empty_distance(cells, every_other);
    int runs = 0;
    for (const Ray& world : random_rays(v, 300, 5u)) {
        const VoxelRay ray = voxel_ray(v, world);
        if (!ray.hit) continue;
        const MarchSamples samples(ray, 0.7f);
        int next = 0;
        march_skipping(cells, samples, [&](std::size_t c) { return !every_other[c]; },
                       [&](int k0, int k1) {
                           EXPECT_GE(k0, next) << "in order, never twice";
                           EXPECT_LT(k0, k1);
                           EXPECT_LE(k1, samples.count);
                           next = k1;
                           ++runs;
                           return true;
                       },
                       &distance);
    }
    EXPECT_GT(runs, 1000);
}

TEST(MacroCells, EmptyDistanceIsTheChessboardDistance) {
    const Volume v = random_volume({61, 45, 23}, {1.0, 1.0, 1.0}, 6u);
    const MacroCells cells(v, 4);
    std::vector<std::uint8_t> sampled(cells.count(), 0);
    std::mt19937 rng(9u);
    for (int n = 0; n < 12; ++n) sampled[rng() % cells.count()] = 1;
    const std::vector<std::uint8_t> distance = empty_distance(cells, sampled);
    for (int z = 0; z < cells.dims.z; ++z)
        for (int y = 0; y < cells.dims.y; ++y)
            for (int x = 0; x < cells.dims.x; ++x) {
                int best = 255;   // brute force: the nearest sampled cell in the max norm
                for (int zz = 0; zz < cells.dims.z; ++zz)
                    for (int yy = 0; yy < cells.dims.y; ++yy)
                        for (int xx = 0; xx < cells.dims.x; ++xx)
                            if (sampled[cells.index({xx, yy, zz})])
                                best = std::min(best, std::max({std::abs(x - xx), std::abs(y - yy), std::abs(z - zz)}));
                ASSERT_EQ(distance[cells.index({x, y, z})], best) << x << "," << y << "," << z;
            }
}

TEST(MacroCells, InvisibleCellsLookUpZeroEverywhere) {
    const Volume v = random_volume({40, 40, 20}, {1.0, 1.0, 1.0}, 4u);
    const MacroCells cells(v, 8);
    const TransferFunction tf = load_transfer_function("ct-bone");
    const TransferTable table(tf, 0.5f, v.value_min, v.value_max);
    const std::vector<std::uint8_t> visible = visible_cells(cells, table);
    const VoxelGrid<std::int16_t> grid(v, v.voxels<std::int16_t>());
    std::mt19937 rng(5u);
    std::uniform_real_distribution<float> u(-1.0f, 9.0f);   // the footprint, margin included
    int invisible = 0, visible_count = 0;
    for (int cz = 0; cz < cells.dims.z; ++cz)
        for (int cy = 0; cy < cells.dims.y; ++cy)
            for (int cx = 0; cx < cells.dims.x; ++cx) {
                const std::size_t c = cells.index({cx, cy, cz});
                if (visible[c]) { ++visible_count; continue; }
                ++invisible;
                for (int n = 0; n < 200; ++n) {
                    const glm::vec3 p = glm::vec3(cx * 8 + u(rng), cy * 8 + u(rng), cz * 8 + u(rng));
                    EXPECT_EQ(table.lookup(grid.linear(p)), glm::vec4(0.0f));
                    EXPECT_EQ(table.lookup(grid.nearest(p)), glm::vec4(0.0f));
                }
            }
    EXPECT_GT(invisible, 10) << "the test volume should have empty cells";
    EXPECT_GT(visible_count, 0) << "and some visible ones (the blobs)";
}

// The other half of eq. 1: skipping must also happen.  A cell whose footprint holds air only
// (values up to -801 HU here, far below ct-bone's first visible value) is invisible; the blobs'
// cells are visible.  (An "every cell is visible" answer keeps the image right and skips nothing.)
TEST(MacroCells, CellsOfAirAreInvisible) {
    const Volume v = random_volume({40, 40, 20}, {1.0, 1.0, 1.0}, 4u);
    const MacroCells cells(v, 4);
    const TransferFunction tf = load_transfer_function("ct-bone");
    const TransferTable table(tf, 0.5f, v.value_min, v.value_max);
    ASSERT_GT(table.invisible_below, -700.0f) << "ct-bone should show nothing of air";
    const std::vector<std::uint8_t> visible = visible_cells(cells, table);
    int air = 0, blobs = 0;
    for (std::size_t c = 0; c < cells.count(); ++c) {
        if (cells.value_max[c] <= -801.0f) {
            ++air;
            EXPECT_FALSE(visible[c]) << "cell " << c << ": values " << cells.value_min[c] << " ... "
                                     << cells.value_max[c] << " HU, all transparent, but marked visible";
        } else if (cells.value_max[c] >= 1200.0f) {
            ++blobs;
            EXPECT_TRUE(visible[c]) << "cell " << c << " holds a blob (1200 HU) but is marked invisible";
        }
    }
    EXPECT_GT(air, 100);
    EXPECT_GT(blobs, 0);
}

// The per-sample test inside the sampled cells (common/cell_max.h, VisibleCellBits; docs/06,
// eq. 5): a cell's bit is set exactly when its largest voxel is at or above invisible_below, so
// the bit says what chapter 04's float per cell says; and a cleared bit really means every sample
// in the cell, trilinear at random positions, is below invisible_below (looks up zero).
TEST(MacroCells, VoxelCellBitsAreChapter04sTest) {
    const Volume v = random_volume({37, 29, 19}, {1.0, 1.0, 1.0}, 5u);
    const TransferTable table(load_transfer_function("ct-bone"), 0.5f, v.value_min, v.value_max);
    const VisibleCellBits bits(v, table.invisible_below);
    const std::vector<float> largest = largest_voxel_per_cell(v);
    const VoxelGrid grid(v, v.voxels<std::int16_t>());
    int set = 0, cleared = 0;
    for (int k = 0; k <= grid.last_cell.z; ++k)
        for (int j = 0; j <= grid.last_cell.y; ++j)
            for (int i = 0; i <= grid.last_cell.x; ++i) {
                const std::ptrdiff_t cell = i + j * grid.stride_y + k * grid.stride_z;
                ASSERT_EQ(bits.may_show(cell), !(largest[std::size_t(cell)] < table.invisible_below)) << "cell " << cell;
                (bits.may_show(cell) ? set : cleared) += 1;
            }
    EXPECT_GT(set, 0);
    EXPECT_GT(cleared, 100);
    std::mt19937 rng(9u);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int n = 0; n < 20000; ++n) {
        const glm::vec3 p(u(rng) * float(v.dims.x - 1), u(rng) * float(v.dims.y - 1), u(rng) * float(v.dims.z - 1));
        if (!bits.may_show(grid.cell_index_in_box(p))) {
            EXPECT_LT(grid.linear_in_box(p), table.invisible_below) << "a cleared cell's sample would show";
        }
    }
}

// MIP's voxel-cell levels (common/cell_max.h, CellMaxLevels; docs/06, eq. 8): every cell's level is
// the smallest whose upper bound covers its largest voxel plus the interpolation slack, so no
// trilinear sample in a cell exceeds upper(level); below(m) is the largest level whose bound is at
// most m, so a cell at or below it never holds a sample above m; and both are tight (one level
// less, or one more, would be wrong), over a window smaller than the data's range (levels 0 and
// 255 occur) and for maxima across it.  Fails for levels rounded down (tried: without the upward
// search) and for below() one level too high (tried): either would skip samples above the maximum.
TEST(MacroCells, MipCellLevelsNeverHideASampleAboveTheMaximum) {
    Volume v = make_volume("uniform", {37, 29, 19}, {1.0, 1.0, 1.0}, VoxelType::int16);   // values all across the window
    std::mt19937 rng(11u);
    for (std::size_t n = 0; n < v.voxel_count(); ++n) v.voxels<std::int16_t>()[n] = std::int16_t(-1000 + int(rng() % 2201));
    v.update_value_range();
    const float lo = 300.0f, hi = 1100.0f;
    const CellMaxLevels levels(v, lo, hi);
    const std::vector<float> largest = largest_voxel_per_cell(v);
    const float slack = interpolation_slack(v);
    const VoxelGrid grid(v, v.voxels<std::int16_t>());
    int black = 0, above_white = 0;
    for (int k = 0; k <= grid.last_cell.z; ++k)
        for (int j = 0; j <= grid.last_cell.y; ++j)
            for (int i = 0; i <= grid.last_cell.x; ++i) {
                const std::ptrdiff_t cell = i + j * grid.stride_y + k * grid.stride_z;
                const int q = levels.level(cell);
                const float bound = largest[std::size_t(cell)] + slack;
                ASSERT_GE(levels.upper(q), bound) << "cell " << cell;
                if (q > 0) { ASSERT_LT(levels.upper(q - 1), bound) << "cell " << cell << ": not the smallest level"; }
                black += q == 0, above_white += q == 255;
            }
    EXPECT_GT(black, 0);
    EXPECT_GT(above_white, 0);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int n = 0; n < 2000; ++n) {
        const float m = lo + u(rng) * (hi - lo);
        const int q = levels.below(m);
        ASSERT_LE(levels.upper(q), m) << m;
        if (q < 254) { ASSERT_GT(levels.upper(q + 1), m) << m << ": not the largest level"; }
    }
    for (int n = 0; n < 20000; ++n) {
        const glm::vec3 p(u(rng) * float(v.dims.x - 1), u(rng) * float(v.dims.y - 1), u(rng) * float(v.dims.z - 1));
        EXPECT_LE(grid.linear_in_box(p), levels.upper(levels.level(grid.cell_index_in_box(p))));
    }
}
