// Gradients and Blinn-Phong shading with a headlight (docs/05_making_it_right.md, "Shading").
//
// 1. The gradient of the reconstructed field by central differences one voxel apart, in voxel
//    coordinates, then per axis divided by the spacing: value units per mm (the volume's axes
//    are the world's, so no rotation is needed).  At the border the differences become
//    one-sided over the distance actually spanned, so the estimate stays the slope there too.
// 2. The normal is the gradient over its length.  Where the length is (near) zero, in the
//    middle of a homogeneous region, the normal is noise or 0/0 = NaN (the zero-gradient
//    pitfall, ../shared/reference/pitfalls.md, 12): below `gradient_floor_per_mm` the sample
//    keeps its unshaded colour, and between one and two floors the two are blended, so that no
//    colour jumps where a gradient crosses the threshold.
// 3. Blinn-Phong with the light at the eye (a headlight): the light and view directions are
//    both -ray direction, so the half vector is too.  Two-sided: a boundary is lit from whichever
//    side the ray meets it, as the normal's sign depends only on which side is denser.
//       colour = min(1, c (ambient + diffuse |n.l|) + specular |n.h|^shininess)  (docs/05, eq. 4)
//    The coefficients are VTK's volume-property defaults.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

#include "sampler.h"

struct ShadingSettings {
    float ambient = 0.2f;                // share of colour lit by no light
    float diffuse = 0.8f;                // Lambert share
    float specular = 0.2f;               // white highlight strength
    float shininess = 10.0f;             // Phong exponent (VTK's SpecularPower)
    float gradient_floor_per_mm = 0.0f;  // below this |gradient| (value units / mm): unshaded
};

// Central differences of the reconstructed field at p (voxel coordinates), in value units per
// mm (docs/05, eq. 2): g_i = (f(p + e_i) - f(p - e_i)) / (2 spacing_i), one-sided at the border.
template <class T>
inline glm::vec3 gradient_per_mm(const VoxelGrid<T>& grid, glm::vec3 p, Interpolation interpolation,
                                 glm::vec3 spacing_mm) {
    glm::vec3 g(0.0f);
    // [exercise:central_difference] g[axis] for each axis: eq. 2, one-sided at the border
    for (int axis = 0; axis < 3; ++axis) {
        glm::vec3 lo = p, hi = p;
        hi[axis] = std::fmin(p[axis] + 1.0f, grid.max_position[axis]);
        lo[axis] = std::fmax(p[axis] - 1.0f, 0.0f);
        const float span_voxels = hi[axis] - lo[axis];
        if (span_voxels > 0.0f)
            g[axis] = (grid.sample(hi, interpolation) - grid.sample(lo, interpolation)) /
                      (span_voxels * spacing_mm[axis]);
    }
    // [/exercise:central_difference]
    return g;
}

// The shaded colour of a sample of colour `rgb` (not premultiplied) with gradient `g` seen along
// `view_direction` (unit, from the eye into the volume), by eq. 4, gated by |g| (step 2).
inline glm::vec3 shade_headlight(glm::vec3 rgb, glm::vec3 g, glm::vec3 view_direction,
                                 const ShadingSettings& s) {
    const float length = glm::length(g);
    const float floor_per_mm = s.gradient_floor_per_mm;
    // Weight of the shaded colour: 0 below the floor, 1 above twice the floor, linear between.
    // A floor of 0 still rejects |g| = 0 (no direction at all).
    const float weight = floor_per_mm > 0.0f
                             ? glm::clamp((length - floor_per_mm) / floor_per_mm, 0.0f, 1.0f)
                             : (length > 0.0f ? 1.0f : 0.0f);
    if (!(weight > 0.0f)) return rgb;                     // also catches a NaN length
    const glm::vec3 normal = g / length;
    const float n_dot_l = std::fabs(glm::dot(normal, view_direction));   // headlight: l = h = -view
    // Clamped to 1: the highlight may not push associated colour past its alpha.
    const glm::vec3 lit = glm::min(rgb * (s.ambient + s.diffuse * n_dot_l) +
                                       glm::vec3(s.specular * std::pow(n_dot_l, s.shininess)), glm::vec3(1.0f));
    return rgb + weight * (lit - rgb);
}
