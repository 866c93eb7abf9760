// The jitter offset (common/jitter.h): a deterministic pixel hash in [0, 1), spread evenly and
// uncorrelated between neighbours; march_with_offset at 0.5 is chapter 04's march exactly, and
// averaged over offsets a ray sum is an unbiased estimate of the integral.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "jitter.h"
#include "phantoms.h"

TEST(Jitter, OffsetIsInUnitIntervalAndDeterministic) {
    for (int y = 0; y < 300; y += 7)
        for (int x = 0; x < 300; x += 3) {
            const float o = pixel_jitter(x, y);
            EXPECT_GE(o, 0.0f);
            EXPECT_LT(o, 1.0f);
            EXPECT_EQ(o, pixel_jitter(x, y)) << "same pixel, same offset";
        }
    EXPECT_NE(pixel_jitter(3, 4, 0u), pixel_jitter(3, 4, 1u)) << "the seed changes the pattern";
    EXPECT_NE(pixel_jitter(3, 4), pixel_jitter(4, 3)) << "x and y are not symmetric";
}

TEST(Jitter, OffsetsAreEvenlySpreadAndNeighboursUncorrelated) {
    constexpr int side = 128, bins = 16;
    std::vector<int> count(bins, 0);
    double sum = 0.0, neighbour_product = 0.0;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            const double o = pixel_jitter(x, y);
            ++count[std::size_t(o * bins)];
            sum += o;
            neighbour_product += (o - 0.5) * (double(pixel_jitter(x + 1, y)) - 0.5);
        }
    const double n = double(side) * side, expected = n / bins;
    double chi2 = 0.0;
    for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
    EXPECT_LT(chi2, 37.7) << "chi-square, 15 degrees of freedom, p = 0.001";
    EXPECT_NEAR(sum / n, 0.5, 0.01);
    // Correlation of horizontal neighbours: variance of a uniform is 1/12; |r| < 0.03.
    EXPECT_LT(std::fabs(neighbour_product / n * 12.0), 0.03);
}

TEST(Jitter, HalfOffsetIsChapter04sMarchBitForBit) {
    const Volume volume = make_volume("v", {37, 20, 11}, {0.9, 1.1, 1.5}, VoxelType::uint8);
    const Ray ray{{-30.0, 7.3, 25.0}, glm::normalize(glm::dvec3(1.0, 0.31, -0.52))};
    const VoxelRay voxel = voxel_ray(volume, ray);
    ASSERT_TRUE(voxel.hit);
    for (float step : {0.37f, 1.0f, 2.9f}) {
        std::vector<glm::vec4> plain, offset;
        march(voxel, step, [&](glm::vec3 p, float l) { plain.emplace_back(p, l); return true; });
        march_with_offset(voxel, step, 0.5f, [&](glm::vec3 p, float l) {
            offset.emplace_back(p, l);
            return true;
        });
        ASSERT_EQ(plain.size(), offset.size());
        for (std::size_t i = 0; i < plain.size(); ++i) EXPECT_EQ(plain[i], offset[i]) << i;
    }
}

TEST(Jitter, JitteredSumIsUnbiasedUnjitteredIsNot) {
    // f(t) = cos(2 pi t / P) over a ray whose step is commensurate with the period: the midpoint
    // sum has a fixed bias, the offset-averaged sum converges to the integral.
    const Volume volume = make_volume("v", {101, 2, 2}, {1.0, 1.0, 1.0}, VoxelType::uint8);
    const Ray ray{{-5.0, 0.5, 0.5}, {1.0, 0.0, 0.0}};
    const VoxelRay voxel = voxel_ray(volume, ray);   // length 100 mm
    const float step = 4.0f, period = 4.0f;
    auto sum_at = [&](float offset) {
        double s = 0.0;
        march_with_offset(voxel, step, offset, [&](glm::vec3 p, float l) {
            s += std::cos(2.0 * M_PI * p.x / period) * l;
            return true;
        });
        return s;
    };
    const double exact = 0.0;   // 25 whole periods
    EXPECT_NEAR(sum_at(0.5f), -100.0, 1e-3) << "every midpoint sits on a trough: bias -L";
    double mean = 0.0;
    constexpr int offsets = 64;
    for (int i = 0; i < offsets; ++i) mean += sum_at((float(i) + 0.5f) / offsets) / offsets;
    EXPECT_NEAR(mean, exact, 1e-3);
}
