// Pre-integration (common/preintegration.h): the table's diagonal is post-classification with
// opacity correction, its entries match a fine direct integration of eq. 5-6, the partial-segment
// correction composes, march_segments cuts the ray as documented, and on a ramp aligned with the
// table the whole ray is exact against the analytic emission-absorption integral.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "preintegration.h"
#include "sampler.h"

namespace {

// Eq. 5 and 6 by brute force in double, on the transfer function itself (not its tabulation).
glm::dvec4 direct_segment(const TransferFunction& tf, double s_front, double s_back, double d_mm) {
    constexpr int n = 20000;
    double transmittance = 1.0;
    glm::dvec3 c(0.0);
    for (int j = 0; j < n; ++j) {
        const double s = s_front + (j + 0.5) / n * (s_back - s_front);
        const double alpha_unit = tf.opacity_at(float(s));
        const double tau = -std::log(std::max(1.0 - alpha_unit, 1e-6)) / tf.unit_distance_mm;
        const double a = 1.0 - std::exp(-tau * d_mm / n);
        c += transmittance * a * glm::dvec3(tf.colour_at(float(s)));
        transmittance *= 1.0 - a;
    }
    return glm::dvec4(c, 1.0 - transmittance);
}

// A narrow box transfer function on [lo, hi] of constant colour and opacity per mm.
TransferFunction box_tf(float lo, float hi, float opacity) {
    TransferFunction tf;
    tf.name = "box";
    tf.opacity = {{lo, 0.0f}, {lo, opacity}, {hi, opacity}, {hi, 0.0f}};
    tf.colour = {{0.0f, glm::vec3(0.2f, 0.6f, 1.0f)}};
    return tf;
}

}  // namespace

TEST(PreIntegration, DiagonalIsPostClassificationWithOpacityCorrection) {
    const TransferFunction tf = load_transfer_function("ct-bone");
    const float step = 0.4785f;
    const PreIntegrationTable table(tf, step, -1024.0f, 3071.0f, 64);
    for (int i = 0; i < table.entries; ++i) {
        const float v = table.value_of(float(i));
        const float alpha = corrected_opacity(tf.opacity_at(v), step, tf.unit_distance_mm);
        const glm::vec4 entry = table.rgba[std::size_t(i) * (table.entries + 1)];
        EXPECT_NEAR(entry.a, alpha, 2e-6f) << v;
        EXPECT_NEAR(entry.r, alpha * tf.colour_at(v).r, 2e-6f) << v;
    }
}

TEST(PreIntegration, EntriesMatchDirectIntegration) {
    const TransferFunction tf = load_transfer_function("ct-bone");
    for (float step : {0.5f, 4.0f}) {
        const PreIntegrationTable table(tf, step, -1024.0f, 3071.0f, 256);
        double worst = 0.0;
        for (int back = 0; back < 256; back += 17)
            for (int front = 0; front < 256; front += 13) {
                const glm::vec4 entry = table.rgba[std::size_t(front) + 256u * std::size_t(back)];
                const glm::dvec4 exact = direct_segment(tf, table.value_of(float(front)),
                                                        table.value_of(float(back)), step);
                for (int c = 0; c < 4; ++c) worst = std::max(worst, std::fabs(entry[c] - exact[c]));
            }
        std::printf("[preintegration] step %g mm: largest entry error %.3g\n", double(step), worst);
        EXPECT_LT(worst, 2e-3) << "step " << step;
    }
}

TEST(PreIntegration, PartialSegmentsComposeToTheFullOne) {
    const TransferFunction tf = load_transfer_function("ct-bone");
    const PreIntegrationTable table(tf, 2.0f, -1024.0f, 3071.0f, 128);
    // Constant value: two half segments composite to exactly the full one.
    const float v = 900.0f;
    const glm::vec4 full = table.lookup(v, v), half = table.lookup(v, v, 1.0f);
    EXPECT_NEAR(1.0f - (1.0f - half.a) * (1.0f - half.a), full.a, 1e-6f);
    EXPECT_NEAR(half.r + (1.0f - half.a) * half.r, full.r, 1e-6f);
    EXPECT_EQ(table.lookup(v, v, 2.0f), full);
}

TEST(PreIntegration, MarchSegmentsCutsTheRayAsDocumented) {
    const Volume volume = make_volume("v", {41, 3, 3}, {1.0, 1.0, 1.0}, VoxelType::uint8);
    const VoxelRay ray = voxel_ray(volume, {{-1.0, 1.0, 1.0}, {1.0, 0.0, 0.0}});   // 40 mm
    for (float offset : {0.0f, 0.25f, 0.999f}) {
        std::vector<float> t_ends, lengths;
        march_segments(ray, 3.0f, offset, [&](glm::vec3 p, float length) {
            t_ends.push_back(p.x);
            lengths.push_back(length);
            return true;
        });
        double total = 0.0;
        for (float l : lengths) total += l;
        EXPECT_NEAR(total, ray.length_mm, 1e-5) << offset;
        EXPECT_FLOAT_EQ(t_ends.back(), ray.length_mm);
        if (offset > 0.0f) { EXPECT_FLOAT_EQ(lengths.front(), offset * 3.0f); }
        for (std::size_t i = 1; i + 1 < lengths.size(); ++i) EXPECT_EQ(lengths[i], 3.0f);
        for (std::size_t i = 1; i < t_ends.size(); ++i) EXPECT_GT(t_ends[i], t_ends[i - 1]);
    }
}

TEST(PreIntegration, ExactOnARampAlignedWithTheTable) {
    // Values i / 255 at voxel i (1 mm apart), so the value along the x axis is t / 255, linear;
    // the table has 256 entries over [0, 1], so with whole-mm steps every segment's ends sit on
    // table entries.  The box [99.5, 110.5] / 255 is an 11 mm shell along the ray; its edges sit
    // halfway between table values, where the linear tabulation keeps the box's integral.
    Volume volume = make_volume("ramp", {256, 3, 3}, {1.0, 1.0, 1.0}, VoxelType::float32);
    float* voxels = volume.voxels<float>();
    for (std::size_t n = 0; n < volume.voxel_count(); ++n) voxels[n] = float(n % 256) / 255.0f;
    volume.update_value_range();
    const VoxelGrid<float> grid(volume, volume.voxels<float>());
    const TransferFunction tf = box_tf(99.5f / 255.0f, 110.5f / 255.0f, 0.12f);
    const VoxelRay ray = voxel_ray(volume, {{-10.0, 1.0, 1.0}, {1.0, 0.0, 0.0}});
    const double exact_alpha = 1.0 - std::pow(1.0 - 0.12, 11.0);   // 11 mm at 0.12 per mm
    for (float step : {1.0f, 3.0f, 8.0f, 16.0f, 32.0f}) {
        const PreIntegrationTable table(tf, step, 0.0f, 1.0f, 256);
        glm::vec4 sum(0.0f);
        float s_front = grid.linear(ray.entry_voxel);
        march_segments(ray, step, 0.0f, [&](glm::vec3 p, float length) {
            const float s_back = grid.linear(p);
            const glm::vec4 segment = table.lookup(s_front, s_back, length);
            sum += (1.0f - sum.a) * segment;   // front-to-back "over" (docs/04)
            s_front = s_back;
            return true;
        });
        EXPECT_NEAR(sum.a, exact_alpha, 1e-4) << "step " << step;
        EXPECT_NEAR(sum.b, exact_alpha * 1.0, 1e-4) << "step " << step;   // colour (.2,.6,1)
    }
}
