// Exercise 02.residual_step (docs/02_sampling.md, "Exercises"): march() ends every ray with one
// residual step of length r = L - n h < h, sampled at its midpoint t_n = n h + r / 2 (docs/02,
// "Marching", eq. 2), so that the steps cover [t_near, t_far] exactly.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ray_march.h"

namespace {

struct Visit {
    glm::vec3 p_voxel;
    float length_mm;
};

// A ray as voxel_ray() makes it: entry point and per-mm direction in voxel coordinates, here of
// a volume with the CT's anisotropic spacing (0.957 x 0.957 x 1.5 mm).
VoxelRay test_ray(float length_mm) {
    VoxelRay ray;
    ray.hit = true;
    ray.entry_voxel = glm::vec3(3.25f, 10.5f, 2.0f);
    ray.direction_voxel = glm::vec3(0.6f, 0.48f, 0.64f) / glm::vec3(0.9570312f, 0.9570312f, 1.5f);
    ray.length_mm = length_mm;
    return ray;
}

std::vector<Visit> visits(const VoxelRay& ray, float step_mm) {
    std::vector<Visit> out;
    march(ray, step_mm, [&](glm::vec3 p, float length_mm) {
        out.push_back({p, length_mm});
        return true;
    });
    return out;
}

struct Case {
    float length_mm, step_mm;
};

// "ray of L mm in steps of h mm", for the messages.
std::string describe(float length_mm, float step_mm) {
    char text[96];
    std::snprintf(text, sizeof text, "ray of %g mm in steps of %g mm", length_mm, step_mm);
    return text;
}

// Lengths that are no whole number of steps: n full steps and a residual.
const Case kCases[] = {{10.0f, 3.0f}, {10.7f, 0.5f}, {0.3f, 0.4785156f}, {1e-3f, 0.5f}, {187.3f, 0.4785156f},
                       {20.0f, 7.5f}};

}  // namespace

TEST(ResidualStep, StepsAddUpToTheRayLength) {
    for (const Case& c : kCases) {
        const std::vector<Visit> v = visits(test_ray(c.length_mm), c.step_mm);
        double covered_mm = 0.0;
        for (const Visit& visit : v) covered_mm += visit.length_mm;
        EXPECT_NEAR(covered_mm, c.length_mm, 1e-5 * c.length_mm)
            << describe(c.length_mm, c.step_mm) << ": the " << v.size() << " steps visited cover " << covered_mm
            << " mm (is the last, shorter step missing?)";
    }
}

TEST(ResidualStep, OneMoreSampleWithItsOwnLength) {
    for (const Case& c : kCases) {
        const RaySteps steps = ray_steps(c.length_mm, c.step_mm);
        const std::vector<Visit> v = visits(test_ray(c.length_mm), c.step_mm);
        ASSERT_EQ(v.size(), std::size_t(steps.full_steps) + 1)
            << describe(c.length_mm, c.step_mm) << ": expected " << steps.full_steps
            << " full steps and one residual step of " << steps.residual_mm << " mm";
        EXPECT_EQ(v.back().length_mm, steps.residual_mm)
            << describe(c.length_mm, c.step_mm) << ": the last step must carry its own length, not the full step's";
    }
}

TEST(ResidualStep, LastSampleAtTheMidpointOfTheResidualStep) {
    for (const Case& c : kCases) {
        const VoxelRay ray = test_ray(c.length_mm);
        const RaySteps steps = ray_steps(c.length_mm, c.step_mm);
        const std::vector<Visit> v = visits(ray, c.step_mm);
        ASSERT_FALSE(v.empty()) << describe(c.length_mm, c.step_mm) << ": no sample at all";
        const double t_mm = double(steps.full_steps) * c.step_mm + 0.5 * steps.residual_mm;   // eq. 2
        const glm::dvec3 want = glm::dvec3(ray.entry_voxel) + t_mm * glm::dvec3(ray.direction_voxel);
        const glm::dvec3 got(v.back().p_voxel);
        EXPECT_NEAR(glm::length(got - want), 0.0, 1e-4)
            << describe(c.length_mm, c.step_mm) << ": the last sample is at (" << got.x << ", " << got.y << ", "
            << got.z << ") voxels, expected the middle of the residual step, t = " << t_mm
            << " mm from the entry: (" << want.x << ", " << want.y << ", " << want.z << ")";
    }
}

TEST(ResidualStep, NoExtraSampleWhenTheStepsFitExactly) {
    // 6 = 4 x 1.5 and 2 = 8 x 0.25 exactly in float: no residual, so no extra sample of length 0.
    for (const Case& c : {Case{6.0f, 1.5f}, Case{2.0f, 0.25f}}) {
        const std::vector<Visit> v = visits(test_ray(c.length_mm), c.step_mm);
        EXPECT_EQ(v.size(), std::size_t(std::lround(c.length_mm / c.step_mm)))
            << describe(c.length_mm, c.step_mm) << " takes " << v.size() << " samples";
    }
    EXPECT_TRUE(visits(test_ray(0.0f), 0.5f).empty()) << "a ray of length 0 (grazing the box) takes no sample";
}

TEST(ResidualStep, StoppingEarlySkipsTheRest) {
    int count = 0;
    march(test_ray(10.0f), 3.0f, [&](glm::vec3, float) { return ++count < 2; });
    EXPECT_EQ(count, 2) << "visit() returned false at the second step: march() must stop there";
}
