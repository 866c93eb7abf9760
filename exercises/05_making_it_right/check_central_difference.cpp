// Exercise 05.central_difference (docs/05_making_it_right.md, "Exercises"): besides the chapter's
// own Shading.* tests (a linear field, where any difference quotient is exact), a quadratic field
// f = a_i n_i^2 along each axis.  At a voxel centre n the central difference over one voxel each
// side, ((n + 1)^2 - (n - 1)^2) / 2 = 2 n, is the exact slope; a forward difference gives 2 n + 1
// and a backward one 2 n - 1, a whole voxel's worth off.
#include <gtest/gtest.h>

#include "shading.h"

namespace {

// value = a.x i^2 + a.y j^2 + a.z k^2 at voxel (i, j, k), float32.
Volume quadratic_volume(glm::ivec3 dims, glm::dvec3 spacing, glm::vec3 a) {
    Volume v = make_volume("quadratic", dims, spacing, VoxelType::float32);
    float* voxels = v.voxels<float>();
    for (int k = 0; k < dims.z; ++k)
        for (int j = 0; j < dims.y; ++j)
            for (int i = 0; i < dims.x; ++i)
                voxels[v.index(i, j, k)] = a.x * float(i * i) + a.y * float(j * j) + a.z * float(k * k);
    v.update_value_range();
    return v;
}

}  // namespace

TEST(CentralDifference, ExactSlopeOfAQuadraticAtInnerVoxelCentres) {
    const glm::dvec3 spacing{0.5, 1.0, 2.0};
    const glm::vec3 a(1.0f, 2.0f, 3.0f);
    const Volume v = quadratic_volume({9, 8, 7}, spacing, a);
    const VoxelGrid<float> grid(v, v.voxels<float>());
    for (Interpolation interpolation : {Interpolation::linear, Interpolation::nearest})
        for (glm::vec3 p : {glm::vec3(1.0f, 1.0f, 1.0f), glm::vec3(4.0f, 3.0f, 2.0f), glm::vec3(7.0f, 6.0f, 5.0f)}) {
            const glm::vec3 g = gradient_per_mm(grid, p, interpolation, glm::vec3(spacing));
            for (int axis = 0; axis < 3; ++axis) {
                const float expected = 2.0f * a[axis] * p[axis] / float(spacing[axis]);   // value per mm
                EXPECT_NEAR(g[axis], expected, 1e-4f)
                    << "axis " << axis << " at voxel (" << p.x << ", " << p.y << ", " << p.z << ")"
                    << (interpolation == Interpolation::linear ? ", linear" : ", nearest");
            }
        }
}
