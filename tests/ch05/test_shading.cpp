// Gradients and shading (common/shading.h): central differences give the world gradient of a
// linear field on an anisotropic grid exactly, also at the border; a zero gradient keeps the
// unshaded colour where the naive normalisation gives NaN; the headlight's extremes.
#include <cmath>

#include <gtest/gtest.h>

#include "shading.h"

namespace {

// value = a.x i + a.y j + a.z k at voxel (i, j, k), float32.
Volume linear_volume(glm::ivec3 dims, glm::dvec3 spacing, glm::vec3 a) {
    Volume v = make_volume("linear", dims, spacing, VoxelType::float32);
    float* voxels = v.voxels<float>();
    for (int k = 0; k < dims.z; ++k)
        for (int j = 0; j < dims.y; ++j)
            for (int i = 0; i < dims.x; ++i) voxels[v.index(i, j, k)] = a.x * i + a.y * j + a.z * k;
    v.update_value_range();
    return v;
}

// The textbook normal: the gradient normalised, no guard.
glm::vec3 naive_shade(glm::vec3 rgb, glm::vec3 g, glm::vec3 view, const ShadingSettings& s) {
    const glm::vec3 n = glm::normalize(g);
    const float n_dot_l = std::fabs(glm::dot(n, view));
    return glm::min(rgb * (s.ambient + s.diffuse * n_dot_l) + glm::vec3(s.specular * std::pow(n_dot_l, s.shininess)),
                    glm::vec3(1.0f));
}

}  // namespace

TEST(Shading, CentralDifferencesGiveTheWorldGradientOnAnAnisotropicGrid) {
    const glm::dvec3 spacing{0.5, 1.0, 2.0};
    const Volume v = linear_volume({9, 7, 5}, spacing, {3.0f, 2.0f, 1.0f});
    const VoxelGrid<float> grid(v, v.voxels<float>());
    const glm::vec3 expected(3.0f / 0.5f, 2.0f / 1.0f, 1.0f / 2.0f);   // value per mm
    for (glm::vec3 p : {glm::vec3(4.2f, 3.1f, 2.5f), glm::vec3(0.0f, 0.0f, 0.0f),
                        glm::vec3(8.0f, 6.0f, 4.0f), glm::vec3(0.4f, 5.7f, 3.9f)}) {
        const glm::vec3 g = gradient_per_mm(grid, p, Interpolation::linear, glm::vec3(spacing));
        for (int axis = 0; axis < 3; ++axis)
            EXPECT_NEAR(g[axis], expected[axis], 1e-4f) << "axis " << axis << " at " << p.x << "," << p.y << "," << p.z;
    }
}

TEST(Shading, ZeroGradientKeepsTheUnshadedColourWhereNaiveGivesNaN) {
    const Volume v = linear_volume({6, 6, 6}, {1.0, 1.0, 1.0}, {0.0f, 0.0f, 0.0f});   // constant
    const VoxelGrid<float> grid(v, v.voxels<float>());
    const glm::vec3 g = gradient_per_mm(grid, {2.5f, 2.5f, 2.5f}, Interpolation::linear, glm::vec3(1.0f));
    ASSERT_EQ(g, glm::vec3(0.0f));
    const glm::vec3 rgb(0.9f, 0.6f, 0.3f), view(0.0f, -1.0f, 0.0f);
    ShadingSettings settings;
    const glm::vec3 gated = shade_headlight(rgb, g, view, settings);
    EXPECT_EQ(gated, rgb);
    EXPECT_TRUE(std::isnan(naive_shade(rgb, g, view, settings).r)) << "the pitfall: 0 / 0";
    // A gradient below the floor is not shaded either; one just above it barely is.
    settings.gradient_floor_per_mm = 0.01f;
    EXPECT_EQ(shade_headlight(rgb, {0.0f, 0.009f, 0.0f}, view, settings), rgb);
    const glm::vec3 just_above = shade_headlight(rgb, {0.0f, 0.0f, 0.0101f}, view, settings);
    EXPECT_NEAR(glm::length(just_above - rgb), 0.0f, 0.01f) << "no jump at the floor";
}

TEST(Shading, HeadlightFacingAndGrazing) {
    const glm::vec3 rgb(0.5f, 0.4f, 0.3f), view(0.0f, 0.0f, 1.0f);
    const ShadingSettings s;
    // Facing (either side): ambient + diffuse = 1, plus the white highlight.
    for (float sign : {1.0f, -1.0f}) {
        const glm::vec3 facing = shade_headlight(rgb, {0.0f, 0.0f, sign * 5.0f}, view, s);
        EXPECT_NEAR(facing.r, 0.5f + 0.2f, 1e-6f);
        EXPECT_NEAR(facing.b, 0.3f + 0.2f, 1e-6f);
    }
    // A bright colour's highlight is clamped at 1.
    EXPECT_EQ(shade_headlight(glm::vec3(0.95f), {0.0f, 0.0f, 1.0f}, view, s), glm::vec3(1.0f));
    // Grazing: ambient only.
    const glm::vec3 grazing = shade_headlight(rgb, {3.0f, 0.0f, 0.0f}, view, s);
    EXPECT_NEAR(grazing.g, 0.2f * 0.4f, 1e-6f);
}
